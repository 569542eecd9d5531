#pragma once
// Synthetic hand-eye problems with known truth, generated like OpenCV's own hand-eye test
// (modules/calib3d/test/test_calibration_hand_eye.cpp): random cam2gripper, target2base and
// gripper2base poses, and optional Gaussian noise on the rotation vector and translation of
// target2cam and gripper2base. Used by the tests and by bench/bench_handeye.
#include <random>

#include "calib/handeye.h"
#include "calib/refine.h"

namespace orslam::calib {

struct SyntheticHandEye {
  HandEyeData data;
  Pose cam_from_hand;    // true X
  Pose board_from_base;  // true Z
};

// n_poses captures; noise == nullptr gives exact data.
SyntheticHandEye simulate_hand_eye(std::mt19937& rng, int n_poses, const PoseNoise* noise);

}  // namespace orslam::calib
