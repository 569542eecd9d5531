#pragma once
// Dynamic landmark rejection in tracking (issue 7; DESIGN.md "Dynamic landmarks"): per
// frame, for the matched landmarks that pose optimization kept (outliers are wrong matches),
// the LC-CRF cues alpha (mean reprojection error over the observing keyframes, level-0 pixels),
// beta (keyframe observations, and the keyframes since the landmark was made), gamma (epipolar
// distance against the frame ~10 back) and the semantic labels, labelled by dynamic::label_frame.
#include <deque>
#include <unordered_map>
#include <unordered_set>

#include "dynamic/dynamic_labelling.h"
#include "slam/frame.h"
#include "slam/map.h"

namespace orslam::slam {

class DynamicRejector {
 public:
  DynamicRejector(dynamic::DynamicMode mode, const FrameGeometry& geometry, int reference_gap = 10);

  // Sets frame.dynamic for the matched features; returns how many were rejected. In semantic
  // modes, features on human pixels that match no landmark are also set (so that no landmark is
  // made of them), and frames without labels reuse each landmark's label from the last labelled
  // frame that saw it.
  int classify(Frame& frame, const Map& map);
  // Labels that arrive for a keyframe only (after classify ran without them): remembers
  // its landmarks on human pixels and sets frame.dynamic for them and for the unmatched
  // features on people, so the keyframe neither observes nor makes landmarks there.
  void label_keyframe(Frame& frame, const Map& map);

 private:
  void remember_labels(Frame& frame, const Map& map);
  dynamic::DynamicMode mode_;
  FrameGeometry g_;
  int reference_gap_;
  // Recent frames: landmark -> pixel where it was matched.
  std::deque<std::pair<std::uint64_t, std::unordered_map<LandmarkId, Eigen::Vector2d>>> history_;
  // Landmarks on human pixels in the last labelled frame that saw them (labels arrive on some
  // frames only); a landmark leaves when a labelled frame sees it elsewhere or the map erases it.
  std::unordered_set<LandmarkId> on_human_;
};

}  // namespace orslam::slam
