#include <gtest/gtest.h>

#include "core/error.h"
#include "eval/rpe.h"
#include "eval_test_util.h"

namespace orslam {
namespace {

TEST(Rpe, ZeroForIdenticalAndWorldChangedEstimates) {
  const Trajectory gt = test::smooth_trajectory(300);
  const Pose w2_from_w1 = make_pose(so3_exp(Eigen::Vector3d(1.0, 0.2, -0.4)), Eigen::Vector3d(3, 2, 1));
  const RpeResult r = compute_rpe(gt, test::transformed(gt, w2_from_w1));
  EXPECT_LT(r.trans_rmse, 1e-9);
  EXPECT_LT(r.rot_rmse_deg, 1e-6);
  // 30 Hz over 9.97 s: pose i has a partner 30 poses on while i + 30 <= 299.
  EXPECT_EQ(r.pairs, 270u);
}

TEST(Rpe, HandComputedConstantDrift) {
  // Ground truth: still, 10 Hz for 10 s. Estimate: rotates 1.5 deg and moves 2 cm per
  // second about/along z. Pose i pairs with j = i + 10 for i <= 90: every pair's error is
  // one second's drift.
  Trajectory gt, est;
  for (int i = 0; i <= 100; ++i) {
    const double t = i / 10.0;
    gt.push_back({t, Pose::Identity()});
    est.push_back({t, make_pose(so3_exp(Eigen::Vector3d(0, 0, 1.5 * M_PI / 180.0 * t)), Eigen::Vector3d(0, 0, 0.02 * t))});
  }
  const RpeResult r = compute_rpe(gt, est);
  EXPECT_EQ(r.pairs, 91u);
  EXPECT_NEAR(r.rot_mean_deg, 1.5, 1e-9);
  EXPECT_NEAR(r.rot_rmse_deg, 1.5, 1e-9);
  EXPECT_NEAR(r.trans_rmse, 0.02, 1e-12);
  // In frames: delta 5 frames; j = i + 5 for i <= 95.
  RpeOptions frames;
  frames.unit = RpeUnit::frames;
  frames.delta = 5;
  const RpeResult f = compute_rpe(gt, est, frames);
  EXPECT_EQ(f.pairs, 96u);
  EXPECT_NEAR(f.rot_errors_deg.front(), 0.75, 1e-9);
  EXPECT_NEAR(f.rot_errors_deg.back(), 0.75, 1e-9);
  EXPECT_EQ(f.index_pairs.back(), std::make_pair(std::size_t{95}, std::size_t{100}));
}

TEST(Rpe, EndAndTrackingGapPairsSpanTheirDelta) {
  // 2 s at 30 Hz with frames 20-44 lost: ground truth turns 10 deg/s, the estimate 11,
  // so a pair over exactly 1 s has 1 deg of error. The last second's poses and those
  // whose partner would fall in the gap have none (delta / 2 paired them over 0.5-1.5 s).
  Trajectory gt, est;
  for (int i = 0; i < 60; ++i) {
    if (i >= 20 && i < 45) continue;
    const double t = i / 30.0;
    gt.push_back({t, make_pose(so3_exp(Eigen::Vector3d(0, 0, 10.0 * M_PI / 180.0 * t)), Eigen::Vector3d::Zero())});
    est.push_back({t, make_pose(so3_exp(Eigen::Vector3d(0, 0, 11.0 * M_PI / 180.0 * t)), Eigen::Vector3d::Zero())});
  }
  const RpeResult r = compute_rpe(gt, est);
  // Partners of i in 0-19 are frames 30-49, of which 45-49 were tracked: i = 15-19.
  EXPECT_EQ(r.pairs, 5u);
  for (double e : r.rot_errors_deg) EXPECT_NEAR(e, 1.0, 1e-9);
}

TEST(Rpe, MetresUnitUsesTravelledDistance) {
  // 2.5 cm per pose; delta 0.5 m = 20 poses; partners exist for i <= 20.
  Trajectory gt, est;
  for (int i = 0; i <= 40; ++i) {
    const double t = i / 10.0;
    gt.push_back({t, make_pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.025 * i, 0, 0))});
    est.push_back({t, make_pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.025 * i * 1.1, 0, 0))});
  }
  RpeOptions options;
  options.unit = RpeUnit::metres;
  options.delta = 0.5;
  const RpeResult r = compute_rpe(gt, est, options);
  EXPECT_EQ(r.pairs, 21u);
  EXPECT_NEAR(r.trans_errors.front(), 0.05, 1e-9);  // 10% of 0.5 m
  EXPECT_EQ(r.index_pairs.front().second, 20u);
}

TEST(Rpe, SkipsPairsWithNoPoseNearTheTarget) {
  // Poses at 0, 1, 2, 4 s (median step 1 s): i=0 and i=1 pair with the next pose; i=2's
  // 3 s is a whole second from either pose (more than half a step); i=3 has nothing after.
  Trajectory t;
  for (double s : {0.0, 1.0, 2.0, 4.0}) t.push_back({s, Pose::Identity()});
  const RpeResult r = compute_rpe(t, t);
  EXPECT_EQ(r.pairs, 2u);
  ASSERT_EQ(r.index_pairs.size(), 2u);
  EXPECT_EQ(r.index_pairs[1], std::make_pair(std::size_t{1}, std::size_t{2}));
  RpeOptions long_delta;
  long_delta.delta = 10.0;
  EXPECT_THROW(compute_rpe(t, t, long_delta), DegenerateInputError);
}

TEST(Rpe, ValidatesOptions) {
  EXPECT_THROW(parse_rpe_unit("h"), ConfigError);
  RpeOptions o;
  o.unit = RpeUnit::frames;
  o.delta = 1.5;
  EXPECT_THROW(o.validate(), ConfigError);
}

}  // namespace
}  // namespace orslam
