#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

#include "box_cloud.h"
#include "core/error.h"
#include "fusion/table_geometry.h"
#include "recon/voxel_grid.h"

namespace orslam::fusion {
namespace {

TEST(TableGeometry, RecoversPlaneBoxAndPose) {
  const Pose base_from_true = make_pose(so3_exp(Eigen::Vector3d(0.0, 0.0, 0.5)), Eigen::Vector3d(1.5, -0.4, 0.95));
  const unsigned faces = testing::kTop | testing::kMinusX | testing::kPlusX | testing::kMinusY | testing::kPlusY;
  const recon::Points points =
      recon::transform_points(base_from_true, testing::box_faces(1.9, 0.55, 0.85, faces, 0.01, 0.002f));
  for (const double hint_tilt : {0.0, 0.002}) {  // up known to ~0.1 degree
    TableGeometryOptions options;
    options.up = Eigen::Vector3d(hint_tilt, 0.0, 1.0);
    const TableGeometry table = estimate_table_geometry(points, options);
    EXPECT_GT(table.normal.z(), std::cos(0.5 * M_PI / 180.0));
    EXPECT_NEAR(-table.offset, 0.95, 0.003);  // top plane z = 0.95
    EXPECT_LT(table.plane_rmse, 0.004);
    EXPECT_NEAR(table.size.x(), 1.9, 0.02);
    EXPECT_NEAR(table.size.y(), 0.55, 0.02);
    EXPECT_NEAR(table.size.z(), 0.85, 0.02);
    EXPECT_LT((table.base_from_table.translation() - base_from_true.translation()).norm(), 0.01);
    // x along the long side (either direction).
    EXPECT_GT(std::abs(table.base_from_table.rotation().col(0).dot(base_from_true.rotation().col(0))), 0.9995);
    EXPECT_NEAR(table.box_centre_base.z(), 0.95 - 0.425, 0.01);
  }
}

TEST(TableGeometry, StrayPatchesDoNotStretchTheBox) {
  const unsigned faces = testing::kTop | testing::kMinusX | testing::kPlusX | testing::kMinusY | testing::kPlusY;
  recon::Points points = recon::transform_points(make_pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.0, 0.0, 0.9)),
                                                 testing::box_faces(2.0, 0.6, 0.9, faces, 0.01, 0.002f));
  // A patch of floor 1.5 m to the side and a plane at the table's height 1 m away
  // (another table): neither touches the table.
  for (int i = 0; i < 20; ++i) {
    for (int j = 0; j < 20; ++j) {
      points.emplace_back(0.3f + 0.01f * static_cast<float>(i), 1.8f + 0.01f * static_cast<float>(j), 0.0f);
      points.emplace_back(-0.5f + 0.02f * static_cast<float>(i), -1.3f - 0.01f * static_cast<float>(j), 0.9f);
    }
  }
  const TableGeometry table = estimate_table_geometry(points);
  EXPECT_NEAR(table.size.x(), 2.0, 0.02);
  EXPECT_NEAR(table.size.y(), 0.6, 0.02);
  EXPECT_NEAR(table.size.z(), 0.9, 0.02);
  EXPECT_LT(table.base_from_table.translation().head<2>().norm(), 0.01);
}

// 60 points rising 2-17 cm above the top's edge, each within the object gap of the
// next (false table labels on something held over the table): part of the table
// object, but too sparse to extend its box.
TEST(TableGeometry, SparseBlobsJoinedToTheTableDoNotStretchTheBox) {
  const unsigned faces = testing::kTop | testing::kMinusX | testing::kPlusX | testing::kMinusY | testing::kPlusY;
  recon::Points points = recon::transform_points(make_pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.0, 0.0, 0.9)),
                                                 testing::box_faces(2.0, 0.6, 0.5, faces, 0.01, 0.002f));
  for (int i = 0; i < 60; ++i) {
    const float t = static_cast<float>(i) / 60.0f;
    points.emplace_back(0.95f + 0.02f * std::sin(20.0f * t), -0.1f + 0.03f * t, 0.92f + 0.15f * t);
  }
  TableGeometryOptions options;
  const TableGeometry table = estimate_table_geometry(points, options);
  EXPECT_GT(table.size.z(), 0.49);
  EXPECT_LT(table.size.z(), 0.5 + 0.035);  // at most the slab beyond the top's (and noise)
  EXPECT_NEAR(table.size.x(), 2.0, 0.02);
  options.extent_min_fraction = 0.0;  // every point counts
  EXPECT_NEAR(estimate_table_geometry(points, options).size.z(), 0.67, 0.01);
}

// A person's torso beside the far side, 20 cm out, that the network took for table,
// joined to the table by an arm reaching over the top: a dense face that alone would
// widen the box by 20 cm, hanging on it by a strip of a few points a slab.
TEST(TableGeometry, ADensePatchOnASparseStripDoesNotWidenTheBox) {
  const unsigned faces = testing::kTop | testing::kMinusX | testing::kPlusX | testing::kMinusY | testing::kPlusY;
  recon::Points points = recon::transform_points(make_pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.0, 0.0, 0.9)),
                                                 testing::box_faces(2.0, 0.6, 0.5, faces, 0.01, 0.002f));
  const std::size_t table_points = points.size();
  for (int i = 0; i < 50; ++i) {  // the torso: 0.5 x 0.3 m at y = 0.5
    for (int k = 0; k < 30; ++k) points.emplace_back(0.01f * static_cast<float>(i), 0.5f, 0.82f + 0.01f * static_cast<float>(k));
  }
  for (int i = 0; i <= 30; ++i) {  // the arm: from over the top (y = 0.2) to the torso's top
    const float t = static_cast<float>(i) / 30.0f;
    for (const float x : {0.09f, 0.1f, 0.11f}) points.emplace_back(x, 0.2f + 0.3f * t, 0.91f + 0.2f * t);
  }
  ASSERT_LT(static_cast<double>(points.size() - table_points), 0.05 * static_cast<double>(points.size()));
  const TableGeometry table = estimate_table_geometry(points);
  EXPECT_GT(table.size.y(), 0.59);
  EXPECT_LT(table.size.y(), 0.6 + 0.035);  // at most the slab beyond the side's (and noise)
  EXPECT_NEAR(table.size.x(), 2.0, 0.02);
  EXPECT_LT(std::abs(table.box_centre_base.y()), 0.02);
}

// A 40 cm stretch of the table that no camera saw but for the near drape's hem (a
// person in front of it in every view) leaves a sparse gap with a third of the table
// beyond it: the table goes on.
TEST(TableGeometry, AStretchNoCameraSawDoesNotShortenTheTable) {
  const unsigned faces = testing::kTop | testing::kMinusX | testing::kPlusX | testing::kMinusY | testing::kPlusY;
  recon::Points points;
  for (const Eigen::Vector3f& p : testing::box_faces(2.0, 0.6, 0.5, faces, 0.01, 0.002f)) {
    const bool hidden = p.x() > 0.1f && p.x() < 0.5f && !(p.y() < -0.29f && p.z() < -0.45f);
    if (!hidden) points.emplace_back(p.x(), p.y(), p.z() + 0.9f);
  }
  const TableGeometry table = estimate_table_geometry(points);
  EXPECT_NEAR(table.size.x(), 2.0, 0.02);
  EXPECT_NEAR(table.size.y(), 0.6, 0.02);
}

TEST(TableGeometry, TheTopIsTheTablesLevelNotThePatientsNorTheMostPopulated) {
  // A patient covers the middle of the top; the uncovered rim holds fewer points than
  // the patient's top (joined to it by the patient's sides) and than a floor-level
  // patch below (sampled more densely, not joined: not part of the table).
  const auto at = [](double z) { return make_pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.0, 0.0, z)); };
  const unsigned sides = testing::kMinusX | testing::kPlusX | testing::kMinusY | testing::kPlusY;
  recon::Points points;
  for (const Eigen::Vector3f& p : recon::transform_points(at(0.9), testing::box_faces(2.0, 0.6, 0.3, testing::kTop | sides, 0.01, 0.002f))) {
    if (std::abs(p.z() - 0.9f) > 0.01f || std::abs(p.x()) > 0.73f || std::abs(p.y()) > 0.22f) points.push_back(p);
  }
  std::size_t rim = 0;
  for (const auto& p : points) rim += std::abs(p.z() - 0.9f) <= 0.01f;
  const auto add = [&](double z, double l, double w, double h, unsigned faces, double spacing) {
    const recon::Points part = recon::transform_points(at(z), testing::box_faces(l, w, h, faces, spacing, 0.002f));
    points.insert(points.end(), part.begin(), part.end());
    return part.size();
  };
  EXPECT_GT(add(1.06, 1.45, 0.42, 0.16, testing::kTop | sides, 0.01), rim);  // the patient
  EXPECT_GT(add(0.12, 0.9, 0.55, 0.12, testing::kTop, 0.007), rim);          // the patch
  const TableGeometry table = estimate_table_geometry(points);
  EXPECT_NEAR(-table.offset, 0.9, 0.005);
  EXPECT_NEAR(table.size.x(), 2.0, 0.02);
  EXPECT_NEAR(table.size.z(), 1.06 - 0.6, 0.02);  // patient's top to the sides' lower edge
}

// A camera that sees the top only in a strip beside the patient, and the near side's
// drape: the patient's top spans more area than the strip, but not the table's length.
// The pedestal's foot, joined to the top by the column and seen whole, is shorter too.
TEST(TableGeometry, TheTopIsTheTableLongSurfaceBelowThePatientAboveTheFoot) {
  const auto at = [](double z) { return make_pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.0, 0.0, z)); };
  recon::Points points;
  const auto add = [&](double z, double l, double w, double h, unsigned faces, double spacing, float min_y = -1.0f) {
    for (const Eigen::Vector3f& p : recon::transform_points(at(z), testing::box_faces(l, w, h, faces, spacing, 0.002f))) {
      if (p.y() >= min_y) points.push_back(p);
    }
  };
  add(0.9, 2.0, 0.6, 0.5, testing::kMinusY, 0.01);                        // the near drape
  for (double x = -1.0; x <= 1.0; x += 0.01) {                              // the rim: 8 cm beside the patient
    for (double y = -0.3; y <= -0.22; y += 0.01) points.emplace_back(x, y, 0.9f + 0.002f * std::sin(37.0f * x));
  }
  const unsigned sides = testing::kMinusX | testing::kPlusX | testing::kMinusY | testing::kPlusY;
  add(1.06, 1.45, 0.42, 0.13, testing::kTop | sides, 0.015);  // the patient (its sides seen down to 3 cm above the top)
  add(0.86, 0.3, 0.25, 0.74, sides, 0.01);                      // the column, 4 cm below the top
  add(0.12, 0.9, 0.55, 0.12, testing::kTop | sides, 0.02);      // the foot
  const TableGeometry table = estimate_table_geometry(points);
  EXPECT_NEAR(-table.offset, 0.9, 0.005);
  EXPECT_NEAR(table.size.x(), 2.0, 0.02);
}

// An OR table tilted on purpose keeps its tilt: head down along its length
// (Trendelenburg), or to one side, by a degree.
TEST(TableGeometry, ATiltedTopKeepsItsTilt) {
  const unsigned faces = testing::kTop | testing::kMinusX | testing::kPlusX | testing::kMinusY | testing::kPlusY;
  const double degree = M_PI / 180.0;
  for (const Eigen::Vector3d& tilt : {Eigen::Vector3d(0.0, 1.0 * degree, 0.0), Eigen::Vector3d(1.0 * degree, 0.0, 0.0)}) {
    const Pose base_from_true = make_pose(so3_exp(tilt), Eigen::Vector3d(1.5, -0.4, 0.9));
    const TableGeometry table =
        estimate_table_geometry(recon::transform_points(base_from_true, testing::box_faces(2.0, 0.6, 0.5, faces, 0.01, 0.002f)));
    const double angle = std::acos(std::clamp(table.normal.dot(base_from_true.rotation().col(2)), -1.0, 1.0));
    EXPECT_LT(angle, 0.15 * degree) << tilt.transpose() / degree;
  }
}

TEST(TableGeometry, WithoutUpTheLargestPlaneWinsAndFacesAwayFromTheBody) {
  // Top larger than the sides: the top is found without a hint, its normal pointing up.
  const recon::Points points = testing::box_faces(1.8, 0.7, 0.3, testing::kTop | testing::kMinusY | testing::kPlusX, 0.01);
  TableGeometryOptions options;
  options.up.reset();
  const TableGeometry table = estimate_table_geometry(points, options);
  EXPECT_GT(table.normal.z(), 0.9999);
  EXPECT_NEAR(table.size.z(), 0.3, 0.02);
}

// A first keyframe may see only a drape: no horizontal surface, no table (the
// broadest slice through the drape lay up to 38 cm below the top).
TEST(TableGeometry, ADrapeAloneIsNoTable) {
  const recon::Points drape = testing::box_faces(2.0, 0.6, 0.5, testing::kMinusY | testing::kMinusX, 0.01, 0.002f);
  EXPECT_THROW(estimate_table_geometry(drape), DegenerateInputError);
}

TEST(TableGeometry, RejectsTooFewPoints) {
  EXPECT_THROW(estimate_table_geometry(recon::Points(10, Eigen::Vector3f::Zero())), DegenerateInputError);
  TableGeometryOptions options;
  options.ransac_iterations = 0;
  EXPECT_THROW(options.validate(), ConfigError);
}

// The long axis follows the table's edges, not the bulk of the points: with a corner of
// the top and the sides next to it unseen, the points' principal axis turns by more
// than 5 degrees.
TEST(TableGeometry, TheLongAxisFollowsTheEdgesWhereACornerIsMissing) {
  const double yaw = 0.5;
  const Pose base_from_true = make_pose(so3_exp(Eigen::Vector3d(0.0, 0.0, yaw)), Eigen::Vector3d(1.5, -0.4, 0.9));
  const unsigned faces = testing::kTop | testing::kMinusX | testing::kPlusX | testing::kMinusY | testing::kPlusY;
  recon::Points seen;
  for (const Eigen::Vector3f& p : testing::box_faces(2.0, 0.6, 0.5, faces, 0.01, 0.002f)) {
    if (!(p.x() > 0.3f && p.y() > -0.1f)) seen.push_back(p);
  }
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const Eigen::Vector3f& p : seen) mean += p.head<2>().cast<double>();
  mean /= static_cast<double>(seen.size());
  for (const Eigen::Vector3f& p : seen) covariance += (p.head<2>().cast<double>() - mean) * (p.head<2>().cast<double>() - mean).transpose();
  const Eigen::Vector2d principal = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(covariance).eigenvectors().col(1);
  const double degree = M_PI / 180.0;
  ASSERT_GT(std::atan2(std::abs(principal.y()), std::abs(principal.x())), 5.0 * degree);  // the scene as described
  const TableGeometry table = estimate_table_geometry(recon::transform_points(base_from_true, seen));
  const Eigen::Vector3d x = table.base_from_table.rotation().col(0);
  const Eigen::Vector3d true_x = base_from_true.rotation().col(0), true_y = base_from_true.rotation().col(1);
  EXPECT_LT(std::atan2(std::abs(x.dot(true_y)), std::abs(x.dot(true_x))), 0.1 * degree);
  EXPECT_NEAR(table.size.x(), 2.0, 0.02);
  EXPECT_NEAR(table.size.y(), 0.6, 0.02);
}

// Fused clouds are 10 mm voxel centroids on a lattice of the base frame: the long axis
// follows the table's edges at any yaw, not the lattice's rows.
TEST(TableGeometry, TheLongAxisIgnoresTheVoxelLattice) {
  const unsigned faces = testing::kTop | testing::kMinusX | testing::kPlusX | testing::kMinusY | testing::kPlusY;
  const recon::Points fine = testing::box_faces(2.0, 0.6, 0.5, faces, 0.004, 0.001f);
  const double degree = M_PI / 180.0;
  for (const double yaw : {3.0 * degree, 17.0 * degree, 45.0 * degree, 62.0 * degree}) {
    const Pose base_from_true = make_pose(so3_exp(Eigen::Vector3d(0.0, 0.0, yaw)), Eigen::Vector3d(1.5, -0.4, 0.9));
    const recon::Points voxels = recon::voxel_downsample(recon::transform_points(base_from_true, fine), {.voxel_size = 0.01});
    const TableGeometry table = estimate_table_geometry(voxels);
    const Eigen::Vector3d x = table.base_from_table.rotation().col(0);
    const Eigen::Vector3d true_x = base_from_true.rotation().col(0), true_y = base_from_true.rotation().col(1);
    // Within a quarter of a degree (4 mm at the table's ends); rows of the lattice would
    // pull it to the nearest multiple of 45 degrees.
    EXPECT_LT(std::atan2(std::abs(x.dot(true_y)), std::abs(x.dot(true_x))), 0.25 * degree) << yaw / degree;
    EXPECT_NEAR(table.size.x(), 2.0, 0.02) << yaw / degree;
    EXPECT_NEAR(table.size.y(), 0.6, 0.02) << yaw / degree;
  }
}

// A table as estimate_table_geometry describes it: top centre, long side along yaw.
TableGeometry table_at(const Eigen::Vector3d& top_centre, double yaw, double tilt, const Eigen::Vector3d& size) {
  TableGeometry t;
  const Eigen::Matrix3d rotation = so3_exp(Eigen::Vector3d(tilt, 0.0, 0.0)) * so3_exp(Eigen::Vector3d(0.0, 0.0, yaw));
  t.base_from_table = make_pose(rotation, top_centre);
  t.normal = rotation.col(2);
  t.offset = -t.normal.dot(top_centre);
  t.size = size;
  t.box_centre_base = top_centre - 0.5 * size.z() * t.normal;
  return t;
}

TEST(TableGeometry, PoseErrorAgainstTheTruth) {
  const Eigen::Vector3d size(2.0, 0.6, 0.7);
  const TableGeometry truth = table_at({1.5, -0.4, 0.95}, 0.3, 0.0, size);
  const double deg = M_PI / 180.0;
  // 2 cm along the base's x, 1 cm higher, turned 3 degrees, 5 cm longer.
  const TableGeometry estimate = table_at({1.52, -0.4, 0.96}, 0.3 + 3.0 * deg, 0.0, size + Eigen::Vector3d(0.05, 0.0, 0.0));
  const TablePoseError e = table_pose_error(estimate, truth);
  EXPECT_NEAR(e.centre, std::hypot(0.02, 0.01), 1e-9);
  EXPECT_NEAR(e.top, 0.01, 1e-9);
  EXPECT_NEAR(e.tilt, 0.0, 1e-6);
  EXPECT_NEAR(e.yaw, 3.0 * deg, 1e-9);
  EXPECT_NEAR(e.size.x(), 0.05, 1e-12);
  // The same box with its x axis the other way round: no yaw error.
  EXPECT_NEAR(table_pose_error(table_at({1.5, -0.4, 0.95}, 0.3 + M_PI, 0.0, size), truth).yaw, 0.0, 1e-9);
  // Tilted 2 degrees about the base's x axis, on the same top centre.
  const TablePoseError tilted = table_pose_error(table_at({1.5, -0.4, 0.95}, 0.3, 2.0 * deg, size), truth);
  EXPECT_NEAR(tilted.tilt, 2.0 * deg, 1e-9);
  EXPECT_NEAR(tilted.top, 0.0, 1e-9);
  EXPECT_NEAR(tilted.yaw, 0.0, 1e-3);
}

// Per side: a box whose +x end stops 0.3 m short and whose +y side lies 2 cm out.
TEST(TableGeometry, PoseErrorPerSide) {
  const Eigen::Vector3d size(2.0, 0.6, 0.7);
  const double yaw = 0.3;
  const TableGeometry truth = table_at({1.5, -0.4, 0.95}, yaw, 0.0, size);
  const Eigen::Vector3d x(std::cos(yaw), std::sin(yaw), 0.0), y(-std::sin(yaw), std::cos(yaw), 0.0);
  const TableGeometry estimate =
      table_at(Eigen::Vector3d(1.5, -0.4, 0.95) - 0.15 * x + 0.01 * y, yaw, 0.0, size + Eigen::Vector3d(-0.3, 0.02, 0.0));
  const std::array<double, 4> sides = table_pose_error(estimate, truth).sides;
  EXPECT_NEAR(sides[0], -0.3, 1e-9);  // +x
  EXPECT_NEAR(sides[1], 0.0, 1e-9);   // -x
  EXPECT_NEAR(sides[2], 0.02, 1e-9);  // +y
  EXPECT_NEAR(sides[3], 0.0, 1e-9);   // -y
  // The same box with its axes the other way round: the short end is now its -x.
  const TableGeometry turned = table_at(estimate.base_from_table.translation(), yaw + M_PI, 0.0, estimate.size);
  EXPECT_NEAR(table_pose_error(turned, truth).sides[1], -0.3, 1e-9);
  EXPECT_NEAR(table_pose_error(turned, truth).sides[3], 0.02, 1e-9);
}

// Moving the points moves the table they give.
TEST(TableGeometry, TransformedIsTheTableOfTheMovedPoints) {
  const unsigned faces = testing::kTop | testing::kMinusX | testing::kPlusX | testing::kMinusY | testing::kPlusY;
  const recon::Points points = recon::transform_points(make_pose(so3_exp(Eigen::Vector3d(0.0, 0.0, 0.4)), Eigen::Vector3d(1.0, 0.5, 0.9)),
                                                       testing::box_faces(2.0, 0.6, 0.5, faces, 0.01, 0.002f));
  const Pose moved = make_pose(so3_exp(Eigen::Vector3d(0.0, 0.0, -0.7)), Eigen::Vector3d(-0.3, 0.8, 0.0));  // the robot drove on
  const TableGeometry expected = estimate_table_geometry(recon::transform_points(moved, points));
  const TableGeometry table = transformed(estimate_table_geometry(points), moved);
  EXPECT_LT((table.normal - expected.normal).norm(), 1e-6);
  EXPECT_NEAR(table.offset, expected.offset, 1e-6);
  EXPECT_LT((table.box_centre_base - expected.box_centre_base).norm(), 1e-5);
  const TablePoseError e = table_pose_error(table, expected);
  EXPECT_LT(e.centre, 1e-5);
  EXPECT_LT(e.yaw, 1e-4);
}

}  // namespace
}  // namespace orslam::fusion
