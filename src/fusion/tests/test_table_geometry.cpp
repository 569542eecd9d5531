#include <gtest/gtest.h>

#include <cmath>

#include "box_cloud.h"
#include "core/error.h"
#include "fusion/table_geometry.h"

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

TEST(TableGeometry, TheTopIsTheBroadestLevelNotTheMostPopulated) {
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

TEST(TableGeometry, WithoutUpTheLargestPlaneWinsAndFacesAwayFromTheBody) {
  // Top larger than the sides: the top is found without a hint, its normal pointing up.
  const recon::Points points = testing::box_faces(1.8, 0.7, 0.3, testing::kTop | testing::kMinusY | testing::kPlusX, 0.01);
  TableGeometryOptions options;
  options.up.reset();
  const TableGeometry table = estimate_table_geometry(points, options);
  EXPECT_GT(table.normal.z(), 0.9999);
  EXPECT_NEAR(table.size.z(), 0.3, 0.02);
}

TEST(TableGeometry, RejectsTooFewPoints) {
  EXPECT_THROW(estimate_table_geometry(recon::Points(10, Eigen::Vector3f::Zero())), DegenerateInputError);
  TableGeometryOptions options;
  options.ransac_iterations = 0;
  EXPECT_THROW(options.validate(), ConfigError);
}

}  // namespace
}  // namespace orslam::fusion
