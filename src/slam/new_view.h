#pragma once
// How much of a frame's view a keyframe did not see: the test of a frame asked to
// become a keyframe (FrameInput::make_keyframe, TrackingOptions::requested_keyframe_min_new_view).
#include <opencv2/core.hpp>

#include "geometry/se3.h"
#include "slam/frame.h"

namespace orslam::slam {

// Share of the frame's valid depth pixels (every 8th row and column of depth, CV_16UC1
// in g.depth_scale units at g's size) that lie outside the keyframe's image or behind
// it, both cameras given as cam_from_world. 0 without valid depth.
double new_view_fraction(const cv::Mat& depth, const Pose& cam_from_world, const Pose& keyframe_cam_from_world,
                         const FrameGeometry& g);

}  // namespace orslam::slam
