#pragma once
// Nonlinear refinement of hand-eye (X) and robot-world (Y) calibration with Ceres on
// SE(3): every pose is a unit quaternion on Ceres' quaternion manifold plus a translation,
// so no rotation is ever averaged or updated entry-wise.
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "calib/board.h"
#include "calib/handeye.h"
#include "geometry/camera.h"
#include "geometry/se3.h"

namespace orslam::calib {

struct RefineOptions {
  int max_iterations = 200;
  double huber_px = 2.0;      // robust loss on whitened corner residuals (in sigmas); 0 = plain least squares
  double pixel_sigma = 0.3;   // corner detection noise, px
  // The robot's poses are measurements too: each capture gets a small correction of its
  // T_i with a Gaussian prior of these deviations (0 disables, trusting the kinematics exactly).
  double robot_rotation_sigma_rad = 0.001;
  double robot_translation_sigma_m = 0.001;
  void validate() const;
};

// Board corners seen by the hand camera at capture i (T_i = hand_from_base) and, when a
// static camera (on the base) sees the board at that capture too, its corners.
struct ReprojectionInput {
  BoardSpec board;
  PinholeCamera hand_camera;
  std::vector<std::vector<Eigen::Vector2d>> hand_corners;
  std::vector<Pose> hand_from_base;
  std::optional<PinholeCamera> static_camera;
  std::vector<std::vector<Eigen::Vector2d>> static_corners;  // captures where the static camera saw the board
  void validate() const;
};

struct ReprojectionRefinement {
  Pose cam_from_hand;                      // X
  Pose board_from_base;                    // Z (board fixed to the base)
  std::optional<Pose> static_cam_from_base;  // Y
  std::vector<double> hand_rms_px;         // per capture, after refinement
  std::vector<double> static_rms_px;
  double initial_rms_px = 0.0;             // all corners, before
  double final_rms_px = 0.0;               // all corners, after
  bool converged = false;
};

// Minimizes the reprojection error of all corners in all captures over X, the board pose
// Z, (with a static camera) Y and the per-capture robot pose corrections d_i:
//   hand camera:   p = X * exp(d_i) * T_i * Z^-1 * P_board,  prior d_i ~ N(0, robot sigmas)
//   static camera: p = Y * Z^-1 * P_board      (Y = cam_base_from_base, the paper's K_i^-1 Z)
ReprojectionRefinement refine_reprojection(const ReprojectionInput& input, const Pose& cam_from_hand,
                                           const Pose& board_from_base, const std::optional<Pose>& static_cam_from_base,
                                           const RefineOptions& options = {});

// Noise of the measured poses, as in OpenCV's hand-eye test: the rotation vector and the
// translation of cam_from_board (target) and base_from_hand (robot) perturbed by Gaussians.
struct PoseNoise {
  double target_rotation_rad = 0.002;
  double target_translation_m = 0.005;
  double robot_rotation_rad = 0.001;
  double robot_translation_m = 0.001;
  void validate() const;
};

struct PosePairRefinement {
  Pose cam_from_hand;  // X
  Pose Z;              // S_i X T_i, constant
  double initial_cost = 0.0;
  double final_cost = 0.0;
};

// With poses only: maximum-likelihood refinement of the AX = XB consistency in the
// absolute form of DESIGN.md, S_i X T_i = Z for all i (every pair's A X = X B follows).
// Capture i contributes r_i = log(T_i^-1 X^-1 S_i^-1 Z) (identity when consistent),
// whitened by its covariance propagated from the robot and target noise through the
// SE(3) adjoint, so rotation and translation are weighted by their noise.
PosePairRefinement refine_pose_pairs(const HandEyeData& data, const Pose& cam_from_hand, const PoseNoise& noise = {},
                                     int max_iterations = 100);

}  // namespace orslam::calib
