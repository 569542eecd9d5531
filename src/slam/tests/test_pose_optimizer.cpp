#include <gtest/gtest.h>

#include <random>

#include "slam/pose_optimizer.h"

namespace orslam::slam {
namespace {

const Intrinsics kK{535.4, 539.2, 320.1, 247.6, 40.0};

TEST(PoseOptimizer, AnalyticJacobianMatchesNumericalDerivative) {
  const Eigen::Vector3d p(0.3, -0.2, 1.7);
  const Eigen::Matrix<double, 3, 6> J = project_stereo_jacobian(kK, p);
  const double h = 1e-6;
  for (int k = 0; k < 6; ++k) {
    Vector6d xi = Vector6d::Zero();
    xi[k] = h;
    const Eigen::Vector3d plus = project_stereo(kK, se3_exp(xi) * p);
    xi[k] = -h;
    const Eigen::Vector3d minus = project_stereo(kK, se3_exp(xi) * p);
    const Eigen::Vector3d numeric = (plus - minus) / (2 * h);
    EXPECT_LT((numeric - J.col(k)).norm(), 1e-4 * (1.0 + numeric.norm())) << "column " << k;
  }
}

std::vector<PoseObservation> synthetic_observations(const Pose& cam_from_world, int n, double outlier_fraction,
                                                    unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(-1.5, 1.5), uz(1.0, 4.0), u01(0, 1);
  std::normal_distribution<double> noise(0.0, 0.5);
  std::vector<PoseObservation> obs;
  const Pose world_from_cam = cam_from_world.inverse();
  while (static_cast<int>(obs.size()) < n) {
    const double z = uz(rng);
    const Eigen::Vector3d pc(ux(rng) * z / 2, ux(rng) * z / 2.5, z);
    const Eigen::Vector3d pred = project_stereo(kK, pc);
    if (pred.x() < 0 || pred.x() > 640 || pred.y() < 0 || pred.y() > 480) continue;
    PoseObservation o;
    o.point_world = world_from_cam * pc;
    o.pixel = pred.head<2>() + Eigen::Vector2d(noise(rng), noise(rng));
    o.u_right = obs.size() % 3 == 0 ? -1.0 : pred.z() + noise(rng);
    if (u01(rng) < outlier_fraction) o.pixel += Eigen::Vector2d(40 + 100 * u01(rng), -30 - 50 * u01(rng));
    obs.push_back(o);
  }
  return obs;
}

TEST(PoseOptimizer, RecoversAKnownPoseDespiteOutliers) {
  Vector6d xi;
  xi << 0.1, -0.05, 0.2, 0.05, -0.1, 0.03;
  const Pose truth = se3_exp(xi);
  const auto obs = synthetic_observations(truth, 300, 0.2, 7);
  Vector6d d;
  d << 0.03, 0.02, -0.04, 0.02, 0.01, -0.02;
  const PoseOptimizerResult r = optimize_pose(kK, se3_exp(d) * truth, obs);
  EXPECT_LT((r.cam_from_world.translation() - truth.translation()).norm(), 0.005);
  EXPECT_LT(rotation_angle(r.cam_from_world.rotation() * truth.rotation().transpose()), 0.002);
  EXPECT_GT(r.inliers, 200);
  EXPECT_LT(r.inliers, 260);  // the outliers were found
}

double orthonormality_error(const Pose& pose) {
  return (pose.linear().transpose() * pose.linear() - Eigen::Matrix3d::Identity()).norm();
}

// Tracking's loop for a camera that stands still: each frame starts from the constant-
// velocity prediction (velocity = last * previous^-1, with Pose::inverse() transposing).
// A rotation slightly off orthonormal would triple each frame; the optimizer starts
// from a rigid pose, so it never grows.
TEST(PoseOptimizer, TrackingsPredictionLoopKeepsPosesRigid) {
  Vector6d xi;
  xi << 0.1, -0.05, 0.2, 0.05, -0.1, 0.03;
  const Pose truth = se3_exp(xi);
  const auto obs = synthetic_observations(truth, 200, 0.0, 3);
  Pose previous = truth, last = truth;
  last.linear() *= 1.0 + 1e-6;  // as rounding leaves it, exaggerated
  for (int frame = 0; frame < 40; ++frame) {
    const Pose velocity = last * previous.inverse();
    const PoseOptimizerResult r = optimize_pose(kK, velocity * last, obs);
    previous = last;
    last = r.cam_from_world;
    ASSERT_LT(orthonormality_error(last), 1e-12) << "frame " << frame;
  }
  EXPECT_LT((last.translation() - truth.translation()).norm(), 0.002);
}

TEST(PoseOptimizer, TooFewObservationsLeaveThePose) {
  const Pose initial = Pose::Identity();
  const PoseOptimizerResult r = optimize_pose(kK, initial, {});
  EXPECT_EQ(r.inliers, 0);
  EXPECT_TRUE(r.cam_from_world.isApprox(initial));
}

}  // namespace
}  // namespace orslam::slam
