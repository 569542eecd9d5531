#pragma once
// Pose-only optimization (ORB-SLAM's PoseOptimization) with a hand-written
// Gauss-Newton on analytic Jacobians: landmarks fixed, robust Huber kernel, four
// rounds with chi-square outlier classification in between.
#include <vector>

#include <Eigen/Core>

#include "geometry/se3.h"

namespace orslam::slam {

struct Intrinsics {
  double fx = 0, fy = 0, cx = 0, cy = 0, bf = 0;
};

// One observation of a fixed world point: undistorted pixel, optional virtual right
// coordinate (u_right < 0: monocular), and the information 1 / sigma^2 of its level.
struct PoseObservation {
  Eigen::Vector3d point_world = Eigen::Vector3d::Zero();
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  double u_right = -1.0;
  double information = 1.0;
};

struct PoseOptimizerOptions {
  int rounds = 4;
  int iterations = 10;
  double chi2_mono = 5.991;    // 95% for 2 dof
  double chi2_stereo = 7.815;  // 95% for 3 dof
};

struct PoseOptimizerResult {
  Pose cam_from_world = Pose::Identity();
  std::vector<char> inlier;  // per observation
  int inliers = 0;
};

// Predicted (u, v, u_right) of a camera-frame point and the Jacobian of that prediction
// with respect to a left perturbation xi = [rho; phi] of cam_from_world
// (exp(xi) * cam_from_world). Rows: u, v, u_right.
Eigen::Vector3d project_stereo(const Intrinsics& k, const Eigen::Vector3d& point_cam);
Eigen::Matrix<double, 3, 6> project_stereo_jacobian(const Intrinsics& k, const Eigen::Vector3d& point_cam);

// Starts from the initial pose made rigid (its rotation orthonormalized): tracking starts each
// frame from velocity * last pose, and Pose::inverse() transposes, so a rotation off
// orthonormal by e gives the next start 3e off, which exp updates keep. From rounding, a
// docked camera's poses grew 2% off in 100 s, and its pose then ran 10 cm away with 300
// inliers (dynamic 2901, two-minute run).
PoseOptimizerResult optimize_pose(const Intrinsics& k, const Pose& initial_cam_from_world,
                                  const std::vector<PoseObservation>& observations,
                                  const PoseOptimizerOptions& options = {});

}  // namespace orslam::slam
