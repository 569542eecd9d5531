#pragma once
// Bundle adjustment with Ceres on plain data (local BA over covisible keyframes and
// global BA after a loop use the same problem): keyframe poses cam_from_world and
// landmark positions, reprojection residuals in (u, v[, u_right]) whitened by the
// level's sigma, Huber kernel, and a second pass without the outliers of the first.
#include <vector>

#include <Eigen/Core>

#include "geometry/se3.h"
#include "slam/pose_optimizer.h"

namespace orslam::slam {

struct BaObservation {
  int pose = 0;
  int point = 0;
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  double u_right = -1.0;  // < 0: monocular observation
  double information = 1.0;
};

struct BaProblem {
  Intrinsics intrinsics;
  std::vector<Pose> cam_from_world;
  std::vector<char> pose_fixed;  // per pose
  std::vector<Eigen::Vector3d> points;
  std::vector<BaObservation> observations;
};

struct BaOptions {
  int iterations_first = 5;    // with the robust kernel over all observations
  int iterations_second = 10;  // after removing the outliers of the first pass (0: skip)
  double chi2_mono = 5.991;
  double chi2_stereo = 7.815;
  int threads = 1;
};

struct BaResult {
  std::vector<char> inlier;  // per observation, after the final pass
  double initial_cost = 0.0, final_cost = 0.0;
};

// Optimizes problem.cam_from_world (except fixed poses) and problem.points in place.
BaResult bundle_adjust(BaProblem& problem, const BaOptions& options = {});

// Chi-square of one observation for the given pose and point (whitened), -1 when behind the camera.
double observation_chi2(const Intrinsics& k, const Pose& cam_from_world, const Eigen::Vector3d& point,
                        const BaObservation& observation);

}  // namespace orslam::slam
