#include "slam/place_recognition.h"

#include <algorithm>
#include <unordered_set>

namespace orslam::slam {

PlaceRecognition::PlaceRecognition(bow::Vocabulary vocabulary) : vocabulary_(std::move(vocabulary)) {}

std::filesystem::path default_vocabulary_path() { return ORSLAM_DEFAULT_VOCABULARY; }

void PlaceRecognition::add(Keyframe& keyframe) {
  if (keyframe.bow_features.empty()) {
    vocabulary_.transform(keyframe.features.descriptors, keyframe.bow, keyframe.bow_features);
  }
  database_.add(keyframe.id, keyframe.bow);
}

void PlaceRecognition::erase(KeyframeId keyframe) { database_.erase(keyframe); }

void PlaceRecognition::index(Frame& frame) const {
  vocabulary_.transform(frame.features.descriptors, frame.bow, frame.bow_features);
}

std::vector<KeyframeId> PlaceRecognition::relocalization_candidates(const Frame& frame, const Map& map,
                                                                    std::size_t max) const {
  bow::BowVector computed;
  if (frame.bow.empty()) vocabulary_.transform(frame.features.descriptors, computed);
  const bow::BowVector& bow = frame.bow.empty() ? computed : frame.bow;
  std::vector<KeyframeId> out;
  for (const auto& [id, score] : database_.query(bow, 4 * max)) {
    if (map.has_keyframe(id)) out.push_back(id);
    if (out.size() >= max) break;
  }
  return out;
}

std::vector<KeyframeId> PlaceRecognition::loop_candidates(const Map& map, KeyframeId keyframe, KeyframeId min_age) const {
  const Keyframe& kf = map.keyframe(keyframe);
  const std::vector<KeyframeId> neighbours = map.best_covisible(keyframe);
  double min_score = 1.0;
  for (KeyframeId n : neighbours) min_score = std::min(min_score, bow::Vocabulary::score(kf.bow, map.keyframe(n).bow));
  if (neighbours.empty()) return {};
  const std::unordered_set<KeyframeId> connected(neighbours.begin(), neighbours.end());
  std::vector<KeyframeId> out;
  // Ranked over every keyframe sharing a word: with the best 10 only, the keyframe itself
  // and its neighbours took the places of an older one scoring above the bar.
  for (const auto& [id, score] : database_.query(kf.bow, database_.size())) {
    if (id == keyframe || connected.contains(id) || !map.has_keyframe(id) || id + min_age > keyframe) continue;
    if (score >= min_score) out.push_back(id);
  }
  return out;
}

}  // namespace orslam::slam
