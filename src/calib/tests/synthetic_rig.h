#pragma once
// Test fixture until the simulator's calibration preset exists: renders checkerboard images
// through known poses (per-pixel ray casting with supersampling) and writes a rig sequence's
// calibration/ folder with the truth in rig.yaml's ground_truth.
#include <filesystem>
#include <random>

#include <opencv2/core.hpp>

#include "calib/board.h"
#include "io/rig.h"

namespace orslam::calib::testing {

// 8-bit grey image of the board (dark square diagonally outside corner 0, one square of
// white margin, grey background) seen through cam_from_board.
cv::Mat render_board(const PinholeCamera& camera, const Pose& cam_from_board, const BoardSpec& board, int supersample = 3);

// Camera at `centre` (board frame) looking at the board's centre, rolled by `roll` rad.
Pose look_at_board(const BoardSpec& board, const Eigen::Vector3d& centre, double roll);

struct SyntheticRigOptions {
  int captures = 12;
  double pixel_noise = 0.0;  // sigma of additive grey-level noise (0..255)
  double blur_sigma = 0.0;   // Gaussian blur before noise (defocus)
  unsigned seed = 1;
};

struct SyntheticRigTruth {
  Pose X_cam_op_from_op;
  Pose Y_cam_base_from_base;
  Pose board_from_base;
  BoardSpec board;
};

// Writes dir/rig.yaml (cameras "base" and "op", ground_truth), dir/calibration/captures.txt
// and the images. The BASE camera sees the board in every capture.
SyntheticRigTruth write_synthetic_rig(const std::filesystem::path& dir, const SyntheticRigOptions& options);

PinholeCamera test_camera();

}  // namespace orslam::calib::testing
