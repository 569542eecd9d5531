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
  // 30 Hz over 9.97 s: pose i has a partner while t_i + 1 s - 0.5 s <= t_last, i.e. i <= 284.
  EXPECT_EQ(r.pairs, 285u);
}

TEST(Rpe, HandComputedConstantDrift) {
  // Ground truth: still, 10 Hz for 10 s. Estimate: rotates 1.5 deg and moves 2 cm per
  // second about/along z. Pose i pairs with j = min(i + 10, 100) while t_j is within
  // 0.5 s of t_i + 1 s, i.e. for i <= 95; the error of a pair is its interval times the drift.
  Trajectory gt, est;
  for (int i = 0; i <= 100; ++i) {
    const double t = i / 10.0;
    gt.push_back({t, Pose::Identity()});
    est.push_back({t, make_pose(so3_exp(Eigen::Vector3d(0, 0, 1.5 * M_PI / 180.0 * t)), Eigen::Vector3d(0, 0, 0.02 * t))});
  }
  double rot_sum = 0.0, rot_sq = 0.0, trans_sq = 0.0;
  for (int i = 0; i <= 95; ++i) {
    const double interval = (std::min(i + 10, 100) - i) / 10.0;
    rot_sum += 1.5 * interval;
    rot_sq += 2.25 * interval * interval;
    trans_sq += 0.0004 * interval * interval;
  }
  const RpeResult r = compute_rpe(gt, est);
  EXPECT_EQ(r.pairs, 96u);
  EXPECT_NEAR(r.rot_mean_deg, rot_sum / 96.0, 1e-9);
  EXPECT_NEAR(r.rot_rmse_deg, std::sqrt(rot_sq / 96.0), 1e-9);
  EXPECT_NEAR(r.trans_rmse, std::sqrt(trans_sq / 96.0), 1e-12);
  EXPECT_NEAR(r.rot_errors_deg.front(), 1.5, 1e-9);
  // In frames: delta 5 frames; j = min(i + 5, 100) within 2.5 frames, i.e. i <= 97.
  RpeOptions frames;
  frames.unit = RpeUnit::frames;
  frames.delta = 5;
  const RpeResult f = compute_rpe(gt, est, frames);
  EXPECT_EQ(f.pairs, 98u);
  EXPECT_NEAR(f.rot_errors_deg.front(), 0.75, 1e-9);
  EXPECT_NEAR(f.rot_errors_deg.back(), 0.45, 1e-9);  // i = 97, j = 100
}

TEST(Rpe, MetresUnitUsesTravelledDistance) {
  // 2.5 cm per pose; delta 0.5 m = 20 poses; partners exist for i <= 30 (within 0.25 m).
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
  EXPECT_EQ(r.pairs, 31u);
  EXPECT_NEAR(r.trans_errors.front(), 0.05, 1e-9);  // 10% of 0.5 m
  EXPECT_EQ(r.index_pairs.front().second, 20u);
}

TEST(Rpe, SkipsPairsOutsideHalfDelta) {
  // Poses at 0, 1, 3 s: i=0 pairs with 1 s; i=1 has 2 s +- 0.5 empty; i=2 nothing after.
  Trajectory t;
  for (double s : {0.0, 1.0, 3.0}) t.push_back({s, Pose::Identity()});
  const RpeResult r = compute_rpe(t, t);
  EXPECT_EQ(r.pairs, 1u);
  ASSERT_EQ(r.index_pairs.size(), 1u);
  EXPECT_EQ(r.index_pairs[0].second, 1u);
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
