#include <random>

#include <gtest/gtest.h>

#include "core/error.h"
#include "eval/ate.h"
#include "eval_test_util.h"

namespace orslam {
namespace {

TEST(Ate, HandComputedCase) {
  // Ground truth: the corners of a 2 m square. Estimate: the square scaled by 1.1 and
  // shifted. A rigid alignment cannot undo the scale; by symmetry the best fit keeps
  // the centres together with no rotation, so every residual is 0.1 * sqrt(2) m.
  const double corners[4][2] = {{1, 1}, {-1, 1}, {-1, -1}, {1, -1}};
  Trajectory gt, est;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d p(corners[i][0], corners[i][1], 0.0);
    gt.push_back({static_cast<double>(i), make_pose(Eigen::Matrix3d::Identity(), p)});
    est.push_back({i + 0.01, make_pose(Eigen::Matrix3d::Identity(), 1.1 * p + Eigen::Vector3d(5, -3, 2))});
  }
  const AteResult r = compute_ate(gt, est);
  EXPECT_EQ(r.error.count, 4u);
  EXPECT_NEAR(r.error.rmse, 0.1 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(r.error.max, 0.1 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(r.error.std, 0.0, 1e-9);
  EXPECT_LT((r.gt_from_est.rotation - Eigen::Matrix3d::Identity()).norm(), 1e-12);
}

TEST(Ate, InvariantToRigidTransformOfEstimate) {
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 0.005);
  const Trajectory gt = test::smooth_trajectory(300);
  Trajectory est = gt;
  for (auto& p : est) p.pose.translation() += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
  const AteResult a = compute_ate(gt, est);
  const Pose w2_from_w1 = make_pose(so3_exp(Eigen::Vector3d(0.3, -2.0, 1.1)), Eigen::Vector3d(10, -4, 2));
  const AteResult b = compute_ate(gt, test::transformed(est, w2_from_w1));
  EXPECT_NEAR(a.error.rmse, b.error.rmse, 1e-9);
  EXPECT_NEAR(a.error.median, b.error.median, 1e-9);
}

TEST(Ate, KnownNoiseGivesKnownRmse) {
  // Isotropic Gaussian noise sigma per axis: E|e|^2 = 3 sigma^2 (minus 6 dof of the alignment).
  std::mt19937 rng(12);
  const double sigma = 0.01;
  std::normal_distribution<double> noise(0.0, sigma);
  const Trajectory gt = test::smooth_trajectory(20000, 100.0);
  Trajectory est = gt;
  for (auto& p : est) p.pose.translation() += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
  const AteResult r = compute_ate(gt, est);
  EXPECT_NEAR(r.error.rmse, std::sqrt(3.0) * sigma, 0.02 * std::sqrt(3.0) * sigma);
}

TEST(Ate, ScaleAlignmentRecoversMonocularScale) {
  const Trajectory gt = test::smooth_trajectory(200);
  Trajectory est = gt;
  for (auto& p : est) p.pose.translation() *= 0.37;
  AteOptions options;
  options.estimate_scale = true;
  const AteResult r = compute_ate(gt, est, options);
  EXPECT_NEAR(r.error.rmse, 0.0, 1e-9);
  EXPECT_NEAR(r.gt_from_est.scale, 1.0 / 0.37, 1e-9);
  EXPECT_GT(compute_ate(gt, est).error.rmse, 0.01);  // without scale it cannot fit
}

TEST(Ate, AssociationHandlesOffsetsGapsAndRate) {
  const Trajectory gt = test::smooth_trajectory(1000, 100.0);
  // Estimate at 30 Hz, 0.25 s late, with a 2 s gap.
  Trajectory est;
  for (double s = 0.0; s < 9.9; s += 1.0 / 30.0) {
    if (s > 3.0 && s < 5.0) continue;
    Pose p;
    ASSERT_TRUE(interpolate_pose(gt, 1000.0 + s, p));
    est.push_back({1000.0 + s + 0.25, p});
  }
  AteOptions options;
  // Without the offset every estimate pairs with the pose 0.25 s later: a large error.
  EXPECT_GT(compute_ate(gt, est, options).error.rmse, 0.05);
  options.offset = -0.25;
  const AteResult r = compute_ate(gt, est, options);
  EXPECT_EQ(r.error.count, est.size());
  EXPECT_LT(r.error.rmse, 0.01);  // interpolated vs nearest 100 Hz sample
}

TEST(Ate, TooFewAssociationsIsReported) {
  const Trajectory gt = test::smooth_trajectory(100);
  Trajectory late = gt;
  for (auto& p : late) p.timestamp += 100.0;
  EXPECT_THROW(compute_ate(gt, late), DegenerateInputError);
}

TEST(Ate, RejectsBadOptions) {
  AteOptions options;
  options.max_difference = 0.0;
  EXPECT_THROW(options.validate(), ConfigError);
}

}  // namespace
}  // namespace orslam
