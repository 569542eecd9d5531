#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "calib/handeye.h"
#include "calib/refine.h"
#include "calib/synthetic.h"
#include "core/error.h"

namespace orslam::calib {
namespace {

double rotation_deg(const Pose& a, const Pose& b) { return pose_error(a, b).rotation_deg; }
double translation_m(const Pose& a, const Pose& b) { return pose_error(a, b).translation_mm / 1000.0; }

TEST(HandEye, EverySolverIsExactOnNoiseFreeData) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 5; ++trial) {
    const SyntheticHandEye s = simulate_hand_eye(rng, 10, nullptr);
    for (HandEyeMethod m : all_hand_eye_methods()) {
      const Pose x = solve_hand_eye(s.data, m);
      EXPECT_LT(rotation_deg(x, s.cam_from_hand) * std::numbers::pi / 180.0, 1e-8) << method_name(m);
      EXPECT_LT(translation_m(x, s.cam_from_hand), 1e-8) << method_name(m);
    }
    const Pose z = constant_transform(s.data, solve_hand_eye(s.data, HandEyeMethod::andreff));
    EXPECT_LT(translation_m(z, s.board_from_base), 1e-8);
    const PosePairRefinement r = refine_pose_pairs(s.data, solve_hand_eye(s.data, HandEyeMethod::andreff));
    EXPECT_LT(translation_m(r.cam_from_hand, s.cam_from_hand), 1e-8);
    EXPECT_LT(rotation_deg(r.cam_from_hand, s.cam_from_hand) * std::numbers::pi / 180.0, 1e-8);
  }
}

TEST(HandEye, AndreffSatisfiesAxEqualsXb) {
  std::mt19937 rng(3);
  const SyntheticHandEye s = simulate_hand_eye(rng, 6, nullptr);
  const Pose x = solve_ax_xb_andreff(relative_motions(s.data));
  for (const MotionPair& m : relative_motions(s.data)) {
    EXPECT_LT(((m.A * x).matrix() - (x * m.B).matrix()).norm(), 1e-9);
  }
}

TEST(HandEye, NoisyDataStaysCloseAndRefinementHelps) {
  std::mt19937 rng(11);
  const PoseNoise noise;
  double andreff_t = 0.0, refined_t = 0.0, andreff_r = 0.0, refined_r = 0.0;
  const int trials = 30;
  for (int trial = 0; trial < trials; ++trial) {
    const SyntheticHandEye s = simulate_hand_eye(rng, 10, &noise);
    const Pose hand_from_cam = s.cam_from_hand.inverse();
    const Pose x = solve_hand_eye(s.data, HandEyeMethod::andreff);
    const Pose refined = refine_pose_pairs(s.data, x, noise).cam_from_hand;
    andreff_r += rotation_deg(x.inverse(), hand_from_cam);
    refined_r += rotation_deg(refined.inverse(), hand_from_cam);
    andreff_t += translation_m(x.inverse(), hand_from_cam);
    refined_t += translation_m(refined.inverse(), hand_from_cam);
  }
  // OpenCV's best method reaches about 0.17 deg and 13 mm on this noise model.
  EXPECT_LT(andreff_r / trials, 0.5);
  EXPECT_LT(refined_r / trials, 0.17);
  EXPECT_LT(refined_t / trials, 0.013);
  EXPECT_LT(refined_t, andreff_t);
}

TEST(HandEye, RefusesTooFewCaptures) {
  std::mt19937 rng(5);
  SyntheticHandEye s = simulate_hand_eye(rng, 2, nullptr);
  EXPECT_THROW(check_motion_diversity(s.data), DegenerateInputError);
  try {
    check_motion_diversity(s.data);
  } catch (const DegenerateInputError& e) {
    EXPECT_NE(std::string(e.what()).find("at least 3 usable captures"), std::string::npos) << e.what();
  }
}

// Robot poses rotating only by `max_angle` about axes within a cone around `axis`.
HandEyeData constrained_data(double max_angle_rad, const Eigen::Vector3d& axis, double axis_spread_rad) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Pose x = make_pose(so3_exp(Eigen::Vector3d(0.2, -0.3, 0.1)), Eigen::Vector3d(0.05, 0.02, 0.1));
  const Pose z = make_pose(so3_exp(Eigen::Vector3d(1.0, 0.4, -0.2)), Eigen::Vector3d(0.3, -0.2, 0.8));
  HandEyeData data;
  for (int i = 0; i < 6; ++i) {
    const Eigen::Vector3d tilt = axis_spread_rad * Eigen::Vector3d(u(rng), u(rng), u(rng));
    const Eigen::Vector3d a = (so3_exp(tilt) * axis).normalized();
    const Pose t = make_pose(so3_exp(a * max_angle_rad * u(rng)), Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.3);
    data.hand_from_base.push_back(t);
    data.board_from_cam.push_back(z * t.inverse() * x.inverse());
  }
  return data;
}

TEST(HandEye, RefusesTooSmallRotations) {
  const HandEyeData data = constrained_data(0.5 * std::numbers::pi / 180.0, Eigen::Vector3d::UnitZ(), 1.0);
  try {
    check_motion_diversity(data);
    FAIL() << "small rotations accepted";
  } catch (const DegenerateInputError& e) {
    EXPECT_NE(std::string(e.what()).find("rotations too small"), std::string::npos) << e.what();
  }
}

TEST(HandEye, RefusesParallelRotationAxes) {
  const HandEyeData data = constrained_data(0.6, Eigen::Vector3d(1, 1, 0).normalized(), 0.005);
  try {
    check_motion_diversity(data);
    FAIL() << "parallel axes accepted";
  } catch (const DegenerateInputError& e) {
    EXPECT_NE(std::string(e.what()).find("axes nearly parallel"), std::string::npos) << e.what();
  }
  // The same motions with varied axes pass.
  EXPECT_NO_THROW(check_motion_diversity(constrained_data(0.6, Eigen::Vector3d::UnitX(), 0.5)));
}

TEST(HandEye, PoseMeanIsOnSe3) {
  const Pose a = make_pose(so3_exp(Eigen::Vector3d(0, 0, 0.4)), Eigen::Vector3d(1, 0, 0));
  const Pose b = make_pose(so3_exp(Eigen::Vector3d(0, 0, -0.2)), Eigen::Vector3d(0, 1, 0));
  const Pose m = pose_mean({a, b});
  EXPECT_NEAR(so3_log(m.linear()).z(), 0.1, 1e-10);
  EXPECT_NEAR(m.linear().determinant(), 1.0, 1e-12);
  EXPECT_TRUE(m.translation().isApprox(Eigen::Vector3d(0.5, 0.5, 0)));
}

TEST(HandEye, ParsesMethodNames) {
  EXPECT_EQ(parse_hand_eye_method("tsai"), HandEyeMethod::cv_tsai);
  EXPECT_EQ(parse_hand_eye_method("andreff"), HandEyeMethod::andreff);
  EXPECT_THROW(parse_hand_eye_method("kabsch"), ConfigError);
}

}  // namespace
}  // namespace orslam::calib
