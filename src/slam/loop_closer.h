#pragma once
// Loop correction (ORB-SLAM2's ComputeSim3 + CorrectLoop for RGB-D, where the scale is
// fixed): descriptor matches between the current and the candidate keyframe's
// landmarks, RANSAC over 3D-3D pairs (Umeyama without scale), correction of the
// current keyframe's neighbourhood, fusion of the matched landmarks, pose-graph
// optimization over the essential graph, landmarks moved with their reference keyframe.
#include "slam/frame.h"
#include "slam/map.h"
#include "slam/options.h"

namespace orslam::slam {

struct LoopClosure {
  bool closed = false;
  KeyframeId loop_keyframe = kNoId;
  int inliers = 0;
};

// Verifies `candidate` for `current` and, when at least options.min_inliers landmark
// pairs agree, corrects the map. Deterministic (fixed RANSAC seed per keyframe id).
LoopClosure close_loop(Map& map, KeyframeId current, KeyframeId candidate, const FrameGeometry& g,
                       const LoopOptions& options);

}  // namespace orslam::slam
