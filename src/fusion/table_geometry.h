#pragma once
// Table geometry for navigation, from the fused cloud in the robot-base frame: the
// table object (the cloud's largest connected part: stray points elsewhere, such as
// a patch of floor the network took for table, neither pick the plane nor stretch
// the box), its top plane (with the up direction: the lowest broad horizontal surface
// in a histogram of heights; without: RANSAC; then a least-squares refit on its
// inliers), an oriented bounding box aligned with the plane (the long axis along the
// table's edges, where the object's points projected onto the plane pile up most
// sharply; extents from all of them, so drapes and a patient on the table count,
// except sparse blobs at the ends and patches hanging on it by a sparse strip: see
// extent_min_fraction), and the table's pose base_from_table (origin on the top plane
// above the box centre, z up along the plane normal, x along the long side).
#include <array>
#include <cstdint>
#include <optional>

#include "recon/point_cloud.h"

namespace orslam::fusion {

struct TableGeometryOptions {
  double plane_threshold = 0.01;       // metres: inlier distance to the top plane
  int ransac_iterations = 300;
  std::size_t ransac_max_points = 5000;  // evenly subsampled for scoring hypotheses
  std::uint32_t seed = 1;
  // Up direction in the base frame (the robot base's z axis points up): the top is
  // the lowest surface along it as long as the table, refits stay within max_up_angle
  // of it, and the normal points along it. It must be accurate to about
  // plane_threshold / table length. Without it the largest plane wins and its normal
  // points away from the bulk of the off-plane points (the table's body hangs below
  // its top).
  std::optional<Eigen::Vector3d> up = Eigen::Vector3d::UnitZ();
  double max_up_angle = 0.17;  // radians (~10 deg)
  std::size_t min_plane_points = 50;
  // Metres: points closer than about this belong to one object; as many sparse slabs in
  // a row cut off a patch beyond them (see extent_min_fraction).
  double object_gap = 0.05;
  // The box ends where slabs (plane_threshold thick) along each axis hold fewer than
  // this fraction of the densest slab's points: 51 points 10-15 cm above the patient
  // that the network took for table (dynamic, seed 31) stretched the height from 0.67
  // to 0.82 m. Sparse slabs over object_gap in a row, with less than a tenth of the
  // points beyond, end it there too.
  double extent_min_fraction = 0.01;
  void validate() const;
};

// The box's sides in the order of TableGeometry::sides_seen and TablePoseError::sides,
// as metrics.json names them.
constexpr std::array<const char*, 4> kTableSideNames{"+x", "-x", "+y", "-y"};

struct TableGeometry {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // top plane: normal . p + offset = 0, normal up
  double offset = 0.0;
  std::size_t plane_inliers = 0;
  double plane_rmse = 0.0;  // metres
  Pose base_from_table = Pose::Identity();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // box length (x), width (y), height (z) in metres
  Eigen::Vector3d box_centre_base = Eigen::Vector3d::Zero();
  // Whether views saw where each side ends (+x, -x, +y, -y of base_from_table;
  // table_sides.h); nullopt until looked at.
  std::optional<std::array<bool, 4>> sides_seen;  // names: kTableSideNames
  std::array<bool, 4> sides_extended{};  // moved out to the table's known size (table_sides.h)
};

// Throws DegenerateInputError when no plane with min_plane_points inliers exists (with
// `up`: no horizontal surface among the levels of the height histogram).
TableGeometry estimate_table_geometry(const recon::Points& points_base, const TableGeometryOptions& options = {});

// The same table in another frame (new_from_old: a rigid motion).
TableGeometry transformed(const TableGeometry& table, const Pose& new_from_old);

// How far an estimate lies from the true table (both in one frame): what a robot that
// navigates by it would be off by.
struct TablePoseError {
  double centre = 0.0;  // metres between the boxes' centres
  double top = 0.0;     // metres from the true top's centre to the estimated top plane
  double tilt = 0.0;    // radians between the normals
  double yaw = 0.0;     // radians between the long sides about the normal, in [0, pi/2] (a box has no front)
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // estimate minus truth, metres
  // Per side of the estimate (+x, -x, +y, -y of its base_from_table): how far it lies
  // beyond the true box's side facing the same way (negative: the box ends short there).
  std::array<double, 4> sides{};
};
TablePoseError table_pose_error(const TableGeometry& estimate, const TableGeometry& truth);

}  // namespace orslam::fusion
