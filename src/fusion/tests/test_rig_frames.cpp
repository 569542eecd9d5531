#include <gtest/gtest.h>

#include "core/error.h"
#include "fusion/rig_frames.h"

namespace orslam::fusion {
namespace {

Pose some_pose(double a, double b, double c) {
  return make_pose(so3_exp(Eigen::Vector3d(a, b, c)), Eigen::Vector3d(c, -a, b + 0.5));
}

TEST(RigFrames, MatchesTheDesignComposition) {
  RigExtrinsics calibration;
  calibration.X_cam_op_from_op = some_pose(0.1, 0.2, -0.3);
  calibration.Y_cam_base_from_base = some_pose(-0.4, 0.1, 0.2);
  const Pose op_from_base = some_pose(0.3, -0.2, 0.1);
  const Pose world_from_cam_base = some_pose(0.05, 0.6, -0.1);
  // DESIGN.md: world_from_cam_op(t) = world_from_cam_base(t) * Y * T_kin(t)^-1 * X^-1.
  const Pose world_from_cam_op = world_from_cam_base * *calibration.Y_cam_base_from_base * op_from_base.inverse() *
                                 calibration.X_cam_op_from_op->inverse();
  const Pose& X = *calibration.X_cam_op_from_op;
  const Pose& Y = *calibration.Y_cam_base_from_base;
  const Pose base_from_world_b = base_from_world(Mount::base, Y, op_from_base, world_from_cam_base);
  // The OP camera's pose expressed through the BASE camera's world must equal base_from_cam_op.
  EXPECT_TRUE((base_from_world_b * world_from_cam_op).isApprox(base_from_camera(Mount::op, X, op_from_base), 1e-9));
  EXPECT_TRUE(base_from_camera(Mount::base, Y, op_from_base).isApprox(Y.inverse()));
}

TEST(RigFrames, KinematicsInterpolation) {
  const Trajectory kinematics{{1.0, some_pose(0.0, 0.0, 0.0)}, {1.2, some_pose(0.0, 0.0, 0.2)}};
  const Pose mid = op_from_base_at(kinematics, 1.1);
  EXPECT_NEAR(rotation_angle(mid.rotation()), 0.1, 1e-9);
  EXPECT_THROW(op_from_base_at(kinematics, 1.3), DegenerateInputError);  // beyond the samples
}

// A hole in the kinematics log: no pose between samples more than max_gap apart (the arm
// may have moved any way), but still at the samples themselves.
TEST(RigFrames, KinematicsWithAHoleGiveNoPoseInside) {
  const Trajectory kinematics{{1.0, some_pose(0.0, 0.0, 0.0)}, {1.1, some_pose(0.0, 0.0, 0.1)},
                              {3.1, some_pose(0.0, 0.0, 0.3)}, {3.2, some_pose(0.0, 0.0, 0.4)}};
  EXPECT_NO_THROW(op_from_base_at(kinematics, 1.05));
  EXPECT_NO_THROW(op_from_base_at(kinematics, 3.1));
  try {
    op_from_base_at(kinematics, 2.0);
    ADD_FAILURE() << "interpolated across a 2 s hole";
  } catch (const DegenerateInputError& e) {
    EXPECT_NE(std::string(e.what()).find("the samples skip 2.000 s, from 1.100000 to 3.100000"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(op_from_base_at(kinematics, 2.0, 0.05, 2.5));  // a wider max_gap
  const auto gaps = kinematics_gaps(kinematics);
  ASSERT_EQ(gaps.size(), 1u);
  EXPECT_DOUBLE_EQ(gaps[0].first, 1.1);
  EXPECT_DOUBLE_EQ(gaps[0].second, 3.1);
}

}  // namespace
}  // namespace orslam::fusion
