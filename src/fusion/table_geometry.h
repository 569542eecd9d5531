#pragma once
// Table geometry for navigation, from the fused cloud in the robot-base frame: the
// top plane (RANSAC, then a least-squares refit on its inliers), an oriented
// bounding box (PCA of the top-plane points in the plane gives the long axis; the
// height runs from the top down to the lowest point under the top's footprint),
// and the table's pose base_from_table (origin at the centre of the top, z up
// along the plane normal, x along the long side).
#include <cstdint>
#include <optional>

#include "recon/point_cloud.h"

namespace orslam::fusion {

struct TableGeometryOptions {
  double plane_threshold = 0.01;       // metres: inlier distance to the top plane
  int ransac_iterations = 300;
  std::size_t ransac_max_points = 5000;  // evenly subsampled for scoring hypotheses
  std::uint32_t seed = 1;
  // Up direction in the base frame (the robot base's z axis points up): only planes
  // within max_up_angle of it count, and the normal points along it. Without it the
  // largest plane wins and its normal points away from the bulk of the off-plane
  // points (the table's body hangs below its top).
  std::optional<Eigen::Vector3d> up = Eigen::Vector3d::UnitZ();
  double max_up_angle = 0.35;  // radians (~20 deg)
  std::size_t min_plane_points = 50;
  void validate() const;
};

struct TableGeometry {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // top plane: normal . p + offset = 0, normal up
  double offset = 0.0;
  std::size_t plane_inliers = 0;
  double plane_rmse = 0.0;  // metres
  Pose base_from_table = Pose::Identity();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // length (x), width (y), height (z) in metres
  Eigen::Vector3d box_centre_base = Eigen::Vector3d::Zero();
};

// Throws DegenerateInputError when no plane with min_plane_points inliers exists.
TableGeometry estimate_table_geometry(const recon::Points& points_base, const TableGeometryOptions& options = {});

}  // namespace orslam::fusion
