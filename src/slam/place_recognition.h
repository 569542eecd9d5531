#pragma once
// Place recognition with the bag-of-words vocabulary (src/bow): keyframe BoW vectors,
// the keyframe database, and candidate keyframes for relocalization and loop detection.
#include <filesystem>
#include <vector>

#include "bow/keyframe_database.h"
#include "bow/vocabulary.h"
#include "slam/map.h"

namespace orslam::slam {

class PlaceRecognition {
 public:
  explicit PlaceRecognition(bow::Vocabulary vocabulary);

  // Adds the keyframe to the database, filling keyframe.bow / bow_features unless its
  // frame already had them.
  void add(Keyframe& keyframe);
  // A keyframe erased from the map leaves the database (else it holds a ranked place).
  void erase(KeyframeId keyframe);
  // Fills frame.bow and frame.bow_features (the direct index at the keyframes' depth).
  void index(Frame& frame) const;
  // Relocalization: best-scoring live keyframes for the frame's BoW vector (computed here
  // when the frame has none).
  std::vector<KeyframeId> relocalization_candidates(const Frame& frame, const Map& map, std::size_t max = 10) const;
  // Loop detection (ORB-SLAM's DetectLoop; the consistency groups are LoopConsistency): keyframes
  // that score at least the weakest covisible neighbour, are not connected to the
  // keyframe and are at least min_age keyframes older.
  std::vector<KeyframeId> loop_candidates(const Map& map, KeyframeId keyframe, KeyframeId min_age) const;

 private:
  bow::Vocabulary vocabulary_;
  bow::KeyframeDatabase database_;
};

// Default vocabulary file of the repository (data/orb_vocabulary.bin).
std::filesystem::path default_vocabulary_path();

}  // namespace orslam::slam
