#pragma once
// Point-to-plane ICP (Chen & Medioni; the paper caps it at 10 iterations):
// Gauss-Newton on sum_i (n_i . (T p_i - q_i))^2 over nearest-neighbour pairs within
// max_correspondence_distance, left-multiplicative updates T <- exp(delta) T.
// Returns a result struct like small_gicp's RegistrationResult.
#include <string_view>

#include <Eigen/Core>

#include "recon/point_cloud.h"

namespace orslam::recon {

struct IcpOptions {
  int max_iterations = 10;                    // paper: at most 10
  double max_correspondence_distance = 0.05;  // metres
  double translation_tolerance = 1e-5;        // metres: converged when the update is smaller
  double rotation_tolerance = 1e-5;           // radians
  // Also converged when an iteration changes the RMSE and the number of pairs by less
  // than this fraction (Open3D's relative_rmse and relative_fitness): on a map the SLAM
  // pose already fits to a few mm, the remaining iterations slide by microns.
  double relative_tolerance = 1e-3;
  std::size_t min_inliers = 20;               // fewer pairs: stop, not converged
  double max_normal_angle = 0.52;             // radians (30 deg): pairs with less parallel normals are
                                              // rejected when source normals are given (a zero
                                              // source normal: no test for that point)
  double damping = 1e-3;                      // Levenberg-Marquardt lambda, relative to trace(J^T J) / 6
  void validate() const;
};

struct IcpResult {
  Pose target_from_source = Pose::Identity();
  bool converged = false;
  int iterations = 0;
  // Pairs within max_correspondence_distance and their point-to-plane RMS residual
  // (metres) at the returned pose; once converged, before its last step (below tolerance).
  std::size_t num_inliers = 0;
  double rmse = 0.0;
  double initial_rmse = 0.0;    // the same at the initial pose (first linearization)
  Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Zero();  // J^T J, [t; omega]
};

// target_normals are unit normals, one per target point (searched on a PointGrid built
// here). source_normals (empty, or one per source point, any sign) enable the
// normal-angle test, which keeps surfaces that only one cloud saw from pulling on the other's.
IcpResult icp_point_to_plane(const Points& source, const Points& target, const Normals& target_normals,
                             const Pose& initial_target_from_source = Pose::Identity(), const IcpOptions& options = {},
                             const Normals& source_normals = {});

// How far a correction moves the cloud: the displacement of its centroid. Its
// translation alone mixes in the rotation times the cloud's distance from the frame's
// origin (2.5 degrees about a cloud 2.5 m away: |t| 0.109 m, no point moved over 31 mm).
double correction_shift(const Pose& correction, const Points& cloud);

// When a map takes the correction ICP found (Algorithms 1 and 2): enough pairs, and a move
// small enough to be drift rather than a slide onto another surface.
struct IcpAcceptance {
  double min_inlier_fraction = 0.3;  // of the source points
  double max_shift = 0.10;           // metres the correction moves the source's centroid
  double max_rotation = 0.17;        // radians (~10 degrees)
  bool accepts(const IcpResult& result, const Points& source) const;
  void validate(std::string_view owner) const;
};

}  // namespace orslam::recon
