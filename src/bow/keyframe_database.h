#pragma once
// Inverted index word -> keyframes for place recognition (loop detection and
// relocalization), as DBoW2's Database / ORB-SLAM's KeyFrameDatabase. A query
// visits only the keyframes that share a word with it and gets the exact L1
// score, because s(a, b) = sum over common words of min(a_w, b_w).
// Not synchronized: one owner (the map) adds and erases; concurrent const queries are safe.
#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

#include "bow/bow_vector.h"

namespace orslam::bow {

struct QueryMatch {
  std::uint64_t keyframe_id = 0;
  double score = 0.0;              // Vocabulary::score(query, keyframe)
  std::uint32_t shared_words = 0;  // words the query and the keyframe have in common
};

class KeyframeDatabase {
 public:
  // Adds a keyframe; replaces its entry when the id is already present.
  void add(std::uint64_t keyframe_id, const BowVector& bow);
  // Removes a keyframe; does nothing for an unknown id.
  void erase(std::uint64_t keyframe_id);
  void clear();

  // Keyframes sharing at least one word with `bow`, best score first (ties: lower
  // id first), at most max_results of them.
  std::vector<std::pair<std::uint64_t, double>> query(const BowVector& bow, std::size_t max_results) const;
  // Same order, with the shared-word count (ORB-SLAM filters loop candidates by it).
  std::vector<QueryMatch> query_matches(const BowVector& bow, std::size_t max_results) const;

  std::size_t size() const { return slot_of_.size(); }
  bool contains(std::uint64_t keyframe_id) const { return slot_of_.contains(keyframe_id); }

 private:
  struct Posting {
    std::uint32_t slot;  // index into slot_keyframe_
    double weight;
  };

  std::vector<std::vector<Posting>> postings_;  // by word id
  std::unordered_map<std::uint64_t, std::uint32_t> slot_of_;
  std::vector<std::uint64_t> slot_keyframe_;
  std::vector<std::vector<std::uint32_t>> slot_words_;  // words of the keyframe in each slot, for erase
  std::vector<std::uint32_t> free_slots_;
};

}  // namespace orslam::bow
