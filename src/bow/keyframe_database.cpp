#include "bow/keyframe_database.h"

#include <algorithm>

namespace orslam::bow {

void KeyframeDatabase::add(std::uint64_t keyframe_id, const BowVector& bow) {
  erase(keyframe_id);
  std::uint32_t slot = 0;
  if (!free_slots_.empty()) {
    slot = free_slots_.back();
    free_slots_.pop_back();
  } else {
    slot = static_cast<std::uint32_t>(slot_keyframe_.size());
    slot_keyframe_.push_back(0);
    slot_words_.emplace_back();
  }
  slot_of_.emplace(keyframe_id, slot);
  slot_keyframe_[slot] = keyframe_id;
  auto& words = slot_words_[slot];
  words.clear();
  for (const auto& [word, weight] : bow) {
    if (word >= postings_.size()) postings_.resize(static_cast<std::size_t>(word) + 1);
    postings_[word].push_back({slot, weight});
    words.push_back(word);
  }
}

void KeyframeDatabase::erase(std::uint64_t keyframe_id) {
  const auto it = slot_of_.find(keyframe_id);
  if (it == slot_of_.end()) return;
  const std::uint32_t slot = it->second;
  for (const std::uint32_t word : slot_words_[slot]) {
    auto& list = postings_[word];
    list.erase(std::remove_if(list.begin(), list.end(), [slot](const Posting& p) { return p.slot == slot; }),
               list.end());
  }
  slot_words_[slot].clear();
  free_slots_.push_back(slot);
  slot_of_.erase(it);
}

void KeyframeDatabase::clear() { *this = KeyframeDatabase{}; }

std::vector<QueryMatch> KeyframeDatabase::query_matches(const BowVector& bow, std::size_t max_results) const {
  std::vector<double> score(slot_keyframe_.size(), 0.0);
  std::vector<std::uint32_t> shared(slot_keyframe_.size(), 0);
  std::vector<std::uint32_t> touched;
  for (const auto& [word, weight] : bow) {
    if (word >= postings_.size()) continue;
    for (const Posting& posting : postings_[word]) {
      if (shared[posting.slot]++ == 0) touched.push_back(posting.slot);
      score[posting.slot] += std::min(weight, posting.weight);
    }
  }
  std::vector<QueryMatch> matches;
  matches.reserve(touched.size());
  for (const std::uint32_t slot : touched) {
    matches.push_back({slot_keyframe_[slot], std::min(score[slot], 1.0), shared[slot]});
  }
  const auto better = [](const QueryMatch& a, const QueryMatch& b) {
    return a.score != b.score ? a.score > b.score : a.keyframe_id < b.keyframe_id;
  };
  if (matches.size() > max_results) {
    std::partial_sort(matches.begin(), matches.begin() + static_cast<std::ptrdiff_t>(max_results), matches.end(),
                      better);
    matches.resize(max_results);
  } else {
    std::sort(matches.begin(), matches.end(), better);
  }
  return matches;
}

std::vector<std::pair<std::uint64_t, double>> KeyframeDatabase::query(const BowVector& bow,
                                                                      std::size_t max_results) const {
  std::vector<std::pair<std::uint64_t, double>> out;
  for (const QueryMatch& m : query_matches(bow, max_results)) out.emplace_back(m.keyframe_id, m.score);
  return out;
}

}  // namespace orslam::bow
