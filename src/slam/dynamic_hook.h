#pragma once
// Dynamic landmark rejection in tracking (issue 7; DESIGN.md "Dynamic landmarks"): per
// frame, for the matched landmarks, the LC-CRF cues alpha (mean reprojection error over
// the observing keyframes), beta (keyframe observations), gamma (epipolar distance
// against the frame ~10 back) and the semantic labels, labelled by dynamic::label_frame.
#include <deque>
#include <unordered_map>

#include "dynamic/dynamic_labelling.h"
#include "slam/frame.h"
#include "slam/map.h"

namespace orslam::slam {

class DynamicRejector {
 public:
  DynamicRejector(dynamic::DynamicMode mode, const FrameGeometry& geometry, int reference_gap = 10);

  // Sets frame.dynamic for the matched features; returns how many were rejected.
  int classify(Frame& frame, const Map& map);

 private:
  dynamic::DynamicMode mode_;
  FrameGeometry g_;
  int reference_gap_;
  // Recent frames: landmark -> pixel where it was matched.
  std::deque<std::pair<std::uint64_t, std::unordered_map<LandmarkId, Eigen::Vector2d>>> history_;
};

}  // namespace orslam::slam
