#include <gtest/gtest.h>

#include <random>

#include "core/error.h"
#include "recon/icp.h"
#include "recon/normals.h"
#include "synthetic.h"

namespace orslam::recon {
namespace {

// Three faces of a box corner plus a bump: constrains all six degrees of freedom.
Points corner_scene(float spacing) {
  Points points;
  const int n = static_cast<int>(0.4f / spacing);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const float a = spacing * static_cast<float>(i), b = spacing * static_cast<float>(j);
      points.emplace_back(a, b, 0.0f);
      points.emplace_back(a, 0.0f, b + spacing);
      points.emplace_back(0.0f, a + spacing, b + spacing);
    }
  }
  return points;
}

TEST(Icp, RecoversKnownOffset) {
  const Points target = corner_scene(0.01f);
  const Normals normals = estimate_normals(target, {.k = 10, .viewpoint = Eigen::Vector3f(1.0f, 1.0f, 1.0f)});
  // source = (target_from_source)^-1 * target with a 2 cm + 3 degree offset.
  const Pose target_from_source = make_pose(so3_exp(Eigen::Vector3d(0.3, -0.5, 0.8).normalized() * (3.0 * M_PI / 180.0)),
                                            Eigen::Vector3d(0.012, -0.01, 0.013));
  ASSERT_NEAR(target_from_source.translation().norm(), 0.02, 0.001);
  std::mt19937 rng(4);
  std::normal_distribution<float> noise(0.0f, 0.0005f);
  Points source = transform_points(target_from_source.inverse(), target);
  for (auto& p : source) p += Eigen::Vector3f(noise(rng), noise(rng), noise(rng));
  const IcpResult result = icp_point_to_plane(source, target, normals, Pose::Identity(),
                                              {.max_iterations = 10, .max_correspondence_distance = 0.05});
  const Pose error = result.target_from_source.inverse() * target_from_source;
  EXPECT_LT(error.translation().norm(), 0.001);
  EXPECT_LT(rotation_angle(error.rotation()), 0.1 * M_PI / 180.0);
  EXPECT_LE(result.iterations, 10);
  EXPECT_GT(result.num_inliers, source.size() * 9 / 10);
  EXPECT_LT(result.rmse, 0.002);
  EXPECT_GT(result.initial_rmse, 4.0 * result.rmse);  // the 2 cm offset's residual at the start
  EXPECT_GT(result.information.trace(), 0.0);
}

// Out of iterations, the residual reported is the one where ICP ended: with a single
// iteration it was the initial one, so a rule asking the correction to lower it never passed.
TEST(Icp, OneIterationReportsTheResidualWhereItEnded) {
  const Points target = corner_scene(0.01f);
  const Normals normals = estimate_normals(target, {.k = 10, .viewpoint = Eigen::Vector3f(1.0f, 1.0f, 1.0f)});
  const Pose target_from_source =
      make_pose(so3_exp(Eigen::Vector3d(0.0, 0.0, 0.5 * M_PI / 180.0)), Eigen::Vector3d(0.004, -0.003, 0.002));
  const Points source = transform_points(target_from_source.inverse(), target);
  const IcpResult one = icp_point_to_plane(source, target, normals, Pose::Identity(),
                                           {.max_iterations = 1, .max_correspondence_distance = 0.05});
  EXPECT_FALSE(one.converged);
  EXPECT_LT(one.rmse, 0.3 * one.initial_rmse);
}

// A correction's shift is how far it moves the cloud, not its translation: a rotation about
// the origin moves a cloud 2.5 m away by the arc.
TEST(Icp, CorrectionShiftIsTheCloudsDisplacement) {
  const Points cloud =
      transform_points(make_pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(2.5, 0.0, 0.0)), corner_scene(0.05f));
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3f& p : cloud) centroid += p.cast<double>();
  centroid /= static_cast<double>(cloud.size());
  // 2.5 degrees about the cloud's centroid: a translation of about 0.11 m, no shift.
  const Eigen::Matrix3d r = so3_exp(Eigen::Vector3d(0.0, 0.0, 2.5 * M_PI / 180.0));
  const Pose about_centroid = make_pose(r, centroid - r * centroid);
  EXPECT_GT(about_centroid.translation().norm(), 0.1);
  EXPECT_LT(correction_shift(about_centroid, cloud), 1e-9);
  EXPECT_NEAR(correction_shift(make_pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.0, 0.03, 0.04)), cloud), 0.05, 1e-9);
}

// A correction is taken with enough pairs and within both limits; each limit alone refuses it.
TEST(Icp, AcceptanceNeedsPairsAndASmallMove) {
  const Points source = corner_scene(0.05f);
  const IcpAcceptance acceptance{.min_inlier_fraction = 0.5, .max_shift = 0.05, .max_rotation = 0.1};
  IcpResult result;
  result.num_inliers = source.size() / 2 + 1;
  result.target_from_source = make_pose(so3_exp(Eigen::Vector3d(0.0, 0.0, 0.05)), Eigen::Vector3d(0.01, 0.0, 0.0));
  EXPECT_TRUE(acceptance.accepts(result, source));
  IcpResult few = result;
  few.num_inliers = source.size() / 2 - 1;
  EXPECT_FALSE(acceptance.accepts(few, source));
  IcpResult far = result;
  far.target_from_source = make_pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.0, 0.06, 0.0));
  EXPECT_FALSE(acceptance.accepts(far, source));
  IcpResult turned = result;
  turned.target_from_source = make_pose(so3_exp(Eigen::Vector3d(0.15, 0.0, 0.0)), Eigen::Vector3d::Zero());
  EXPECT_FALSE((IcpAcceptance{.min_inlier_fraction = 0.5, .max_shift = 10.0, .max_rotation = 0.1}.accepts(turned, source)));
  EXPECT_TRUE((IcpAcceptance{.min_inlier_fraction = 0.5, .max_shift = 10.0, .max_rotation = 0.2}.accepts(turned, source)));
  EXPECT_THROW((IcpAcceptance{.min_inlier_fraction = 1.5}.validate("test")), ConfigError);
  EXPECT_THROW((IcpAcceptance{.max_shift = 0.0}.validate("test")), ConfigError);
}

// Source normals reject pairs whose normals disagree; a zero source normal (none could
// be estimated) lets its point pair as without normals.
TEST(Icp, SourceNormalsRejectPairsAndZeroOnesDoNot) {
  const Points target = corner_scene(0.01f);
  const Normals normals = estimate_normals(target, {.k = 10, .viewpoint = std::nullopt});
  const Points source = transform_points(make_pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.004, -0.003, 0.002)), target);
  const IcpOptions options{.max_iterations = 1, .max_correspondence_distance = 0.05};
  const IcpResult without = icp_point_to_plane(source, target, normals, Pose::Identity(), options);
  const IcpResult zero = icp_point_to_plane(source, target, normals, Pose::Identity(), options,
                                            Normals(source.size(), Eigen::Vector3f::Zero()));
  EXPECT_EQ(zero.num_inliers, without.num_inliers);
  EXPECT_DOUBLE_EQ(zero.rmse, without.rmse);
  // Normals at right angles to every target normal: no pair passes.
  Normals crossed(source.size());
  for (std::size_t i = 0; i < source.size(); ++i) crossed[i] = normals[i].unitOrthogonal();
  EXPECT_EQ(icp_point_to_plane(source, target, normals, Pose::Identity(), options, crossed).num_inliers, 0u);
}

// A source the target already fits to the noise: the fit stops changing after the first
// step, and the relative tolerance ends the iterations there instead of at the cap.
TEST(Icp, StopsWhenAnIterationNoLongerChangesTheFit) {
  const Points target = corner_scene(0.01f);
  const Normals normals = estimate_normals(target, {.k = 10, .viewpoint = Eigen::Vector3f(1.0f, 1.0f, 1.0f)});
  std::mt19937 rng(5);
  std::normal_distribution<float> noise(0.0f, 0.002f);
  Points source = target;
  for (auto& p : source) p += Eigen::Vector3f(noise(rng), noise(rng), noise(rng));
  const IcpOptions settle{.max_iterations = 10, .translation_tolerance = 0.0, .rotation_tolerance = 0.0};
  const IcpResult settled = icp_point_to_plane(source, target, normals, Pose::Identity(), settle);
  EXPECT_TRUE(settled.converged);
  EXPECT_LE(settled.iterations, 3);
  EXPECT_LT(settled.target_from_source.translation().norm(), 0.001);
  IcpOptions never = settle;
  never.relative_tolerance = 0.0;
  const IcpResult capped = icp_point_to_plane(source, target, normals, Pose::Identity(), never);
  EXPECT_FALSE(capped.converged);
  EXPECT_EQ(capped.iterations, 10);
  EXPECT_LT((capped.target_from_source.translation() - settled.target_from_source.translation()).norm(), 0.0005);
}

TEST(Icp, ReportsFailureWithoutCorrespondences) {
  const Points target = corner_scene(0.02f);
  const Normals normals = estimate_normals(target, NormalOptions{.k = 8, .viewpoint = std::nullopt});
  const Points source = transform_points(make_pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(5.0, 0.0, 0.0)), target);
  const IcpResult result = icp_point_to_plane(source, target, normals);
  EXPECT_FALSE(result.converged);
  EXPECT_EQ(result.num_inliers, 0u);
  EXPECT_TRUE(result.target_from_source.isApprox(Pose::Identity()));
}

TEST(Icp, RejectsBadInput) {
  const Points target = corner_scene(0.05f);
  EXPECT_THROW(icp_point_to_plane(target, target, Normals(3), Pose::Identity()), DegenerateInputError);
  EXPECT_THROW(icp_point_to_plane(target, target, estimate_normals(target), Pose::Identity(), {.max_iterations = 0}),
               ConfigError);
  EXPECT_THROW(icp_point_to_plane(target, target, estimate_normals(target), Pose::Identity(), {.relative_tolerance = -1.0}),
               ConfigError);
}

}  // namespace
}  // namespace orslam::recon
