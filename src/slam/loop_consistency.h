#pragma once
// Covisibility consistency of loop candidates (ORB-SLAM2's DetectLoop): a BoW loop
// candidate is accepted only when the candidates of `threshold` consecutive keyframes
// after it fall into groups (a candidate and its covisible keyframes) that share
// keyframes. One keyframe whose appearance happens to match an old place does not close a loop.
#include <set>
#include <vector>

#include "slam/map.h"

namespace orslam::slam {

class LoopConsistency {
 public:
  explicit LoopConsistency(int threshold) : threshold_(threshold) {}

  // Takes the loop candidates of the next keyframe (PlaceRecognition::loop_candidates)
  // and returns those that are consistent enough. A keyframe without candidates
  // breaks every chain.
  std::vector<KeyframeId> confirm(const Map& map, const std::vector<KeyframeId>& candidates);
  // Forgets all chains (after a loop was closed).
  void reset() { groups_.clear(); }

 private:
  struct Group {
    std::set<KeyframeId> keyframes;
    int consistency = 0;
  };
  int threshold_;
  std::vector<Group> groups_;
};

}  // namespace orslam::slam
