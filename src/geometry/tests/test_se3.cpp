#include <random>

#include <gtest/gtest.h>

#include "geometry/se3.h"

namespace orslam {
namespace {

Eigen::Vector3d random_vector(std::mt19937& rng, double scale) {
  std::normal_distribution<double> n(0.0, scale);
  return {n(rng), n(rng), n(rng)};
}

TEST(SO3, ExpLogRoundTrip) {
  std::mt19937 rng(1);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d phi = random_vector(rng, 1.0);
    if (phi.norm() > 3.1) continue;
    EXPECT_LT((so3_log(so3_exp(phi)) - phi).norm(), 1e-10);
  }
  // Tiny and near-pi angles.
  const Eigen::Vector3d tiny(1e-9, -2e-9, 3e-10);
  EXPECT_LT((so3_log(so3_exp(tiny)) - tiny).norm(), 1e-18);
  const Eigen::Vector3d near_pi = Eigen::Vector3d(1, 2, 3).normalized() * (M_PI - 1e-6);
  EXPECT_LT((so3_exp(so3_log(so3_exp(near_pi))) - so3_exp(near_pi)).norm(), 1e-9);
}

TEST(SO3, RotationAngleMatchesLogNorm) {
  std::mt19937 rng(2);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d phi = random_vector(rng, 0.8);
    if (phi.norm() > 3.1) continue;
    EXPECT_NEAR(rotation_angle(so3_exp(phi)), phi.norm(), 1e-12);
  }
  EXPECT_NEAR(rotation_angle(so3_exp(Eigen::Vector3d(1e-8, 0, 0))), 1e-8, 1e-20);
}

TEST(SO3, LeftJacobianMatchesNumericalDerivative) {
  // exp(phi + d) ≈ exp(J_l(phi) d) exp(phi) for small d.
  const Eigen::Vector3d phi(0.3, -0.5, 0.8);
  const Eigen::Matrix3d jl = so3_left_jacobian(phi);
  constexpr double h = 1e-6;
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    d[k] = h;
    const Eigen::Vector3d numeric = so3_log(so3_exp(phi + d) * so3_exp(phi).transpose()) / h;
    EXPECT_LT((numeric - jl.col(k)).norm(), 1e-5);
  }
}

TEST(SE3, ExpLogRoundTrip) {
  std::mt19937 rng(3);
  for (int i = 0; i < 100; ++i) {
    Vector6d xi;
    xi << random_vector(rng, 2.0), random_vector(rng, 0.7);
    EXPECT_LT((se3_log(se3_exp(xi)) - xi).norm(), 1e-9);
  }
}

TEST(SE3, QuaternionRoundTripAndSign) {
  const Pose pose = pose_from_tq(1.0, -2.0, 0.5, 0.1, -0.2, 0.3, -0.9);  // qw < 0 on input
  const auto tq = pose_to_tq(pose);
  EXPECT_GE(tq[6], 0.0);
  EXPECT_LT((pose_from_array(tq).matrix() - pose.matrix()).norm(), 1e-12);
  EXPECT_NEAR(Eigen::Vector4d(tq[3], tq[4], tq[5], tq[6]).norm(), 1.0, 1e-12);
}

TEST(SE3, InterpolationEndpointsAndMidpoint) {
  const Pose a = pose_from_tq(0, 0, 0, 0, 0, 0, 1);
  const Pose b = make_pose(so3_exp(Eigen::Vector3d(0, 0, 1.0)), Eigen::Vector3d(2, 0, 0));
  EXPECT_LT((interpolate(a, b, 0.0).matrix() - a.matrix()).norm(), 1e-12);
  EXPECT_LT((interpolate(a, b, 1.0).matrix() - b.matrix()).norm(), 1e-12);
  const Pose mid = interpolate(a, b, 0.5);
  EXPECT_NEAR(rotation_angle(mid.linear()), 0.5, 1e-12);
  EXPECT_NEAR(mid.translation().x(), 1.0, 1e-12);
}

// A camera at (1, 0, 0) turned 10 degrees about y, against one at the origin: the
// centres are 1 m apart, though cam_from_world's translation differs by the rotated centre.
TEST(SE3, CameraPoseChangeComparesCentresAndRotation) {
  const Pose world_from_a = make_pose(rotation_pose(Eigen::Vector3d::UnitY(), 10.0 * M_PI / 180.0).rotation(),
                                      Eigen::Vector3d(1.0, 0.0, 0.0));
  const CameraPoseChange change = camera_pose_change(world_from_a.inverse(), Pose::Identity());
  EXPECT_NEAR(change.centre_distance, 1.0, 1e-12);
  EXPECT_NEAR(change.angle, 10.0 * M_PI / 180.0, 1e-12);
  EXPECT_EQ(camera_pose_change(world_from_a.inverse(), world_from_a.inverse()).centre_distance, 0.0);
}

TEST(SO3, OrthonormalizeProjectsToRotation) {
  Eigen::Matrix3d noisy = so3_exp(Eigen::Vector3d(0.2, 0.1, -0.4));
  noisy(0, 1) += 0.01;
  const Eigen::Matrix3d r = orthonormalize(noisy);
  EXPECT_LT((r * r.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
  EXPECT_LT((r - noisy).norm(), 0.02);
}

}  // namespace
}  // namespace orslam
