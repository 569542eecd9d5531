#include "slam/loop_consistency.h"

#include <algorithm>

namespace orslam::slam {

std::vector<KeyframeId> LoopConsistency::confirm(const Map& map, const std::vector<KeyframeId>& candidates) {
  std::vector<Group> current;
  std::vector<KeyframeId> confirmed;
  std::vector<char> continued(groups_.size(), 0);
  for (KeyframeId candidate : candidates) {
    Group group;
    group.keyframes.insert(candidate);
    for (KeyframeId n : map.best_covisible(candidate)) group.keyframes.insert(n);
    bool consistent_with_some = false, enough = false;
    for (std::size_t k = 0; k < groups_.size(); ++k) {
      const auto& previous = groups_[k].keyframes;
      const bool shares = std::any_of(group.keyframes.begin(), group.keyframes.end(),
                                      [&](KeyframeId id) { return previous.contains(id); });
      if (!shares) continue;
      consistent_with_some = true;
      const int consistency = groups_[k].consistency + 1;
      if (!continued[k]) {
        current.push_back({group.keyframes, consistency});
        continued[k] = 1;
      }
      if (consistency >= threshold_ && !enough) {
        confirmed.push_back(candidate);
        enough = true;
      }
    }
    if (!consistent_with_some) {
      if (threshold_ == 0) confirmed.push_back(candidate);
      current.push_back({std::move(group.keyframes), 0});
    }
  }
  groups_ = std::move(current);
  return confirmed;
}

}  // namespace orslam::slam
