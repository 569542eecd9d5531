#include <gtest/gtest.h>

#include <array>
#include <random>

#include "slam/bundle_adjustment.h"
#include "slam/local_mapper.h"
#include "slam/pose_graph.h"

namespace orslam::slam {
namespace {

MappingOptions with_max_shift(double metres) {
  MappingOptions options;
  options.max_ba_shift_m = metres;
  return options;
}

const Intrinsics kK{535.4, 539.2, 320.1, 247.6, 40.0};

Pose pose_on_arc(int i) {
  Vector6d xi;
  xi << 0.1 * i, 0.02 * i, 0.0, 0.0, 0.05 * i, 0.0;
  return se3_exp(xi);  // world_from_cam
}

TEST(BundleAdjustment, RecoversPerturbedPosesAndPoints) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> n(0.0, 1.0);
  BaProblem problem;
  problem.intrinsics = kK;
  std::vector<Pose> truth;
  for (int i = 0; i < 5; ++i) {
    truth.push_back(pose_on_arc(i).inverse());
    problem.cam_from_world.push_back(truth.back());
    problem.pose_fixed.push_back(i == 0 ? 1 : 0);
  }
  std::vector<Eigen::Vector3d> points;
  for (int k = 0; k < 200; ++k) points.emplace_back(u(rng) * 1.5, u(rng), 2.5 + u(rng));
  for (int k = 0; k < 200; ++k) {
    problem.points.push_back(points[static_cast<std::size_t>(k)] + 0.03 * Eigen::Vector3d(n(rng), n(rng), n(rng)));
    for (int i = 0; i < 5; ++i) {
      const Eigen::Vector3d pc = truth[static_cast<std::size_t>(i)] * points[static_cast<std::size_t>(k)];
      const Eigen::Vector3d pred = project_stereo(kK, pc);
      problem.observations.push_back({i, k, pred.head<2>(), k % 2 == 0 ? pred.z() : -1.0, 1.0});
    }
  }
  for (int i = 1; i < 5; ++i) {
    Vector6d d;
    d << 0.02 * n(rng), 0.02 * n(rng), 0.02 * n(rng), 0.01 * n(rng), 0.01 * n(rng), 0.01 * n(rng);
    problem.cam_from_world[static_cast<std::size_t>(i)] = se3_exp(d) * truth[static_cast<std::size_t>(i)];
  }
  const BaResult r = bundle_adjust(problem, {.iterations_first = 20, .iterations_second = 10});
  EXPECT_LT(r.final_cost, 1e-6 * r.initial_cost + 1e-6);
  for (int i = 0; i < 5; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    EXPECT_LT((problem.cam_from_world[ui].translation() - truth[ui].translation()).norm(), 1e-4);
  }
  for (std::size_t k = 0; k < points.size(); ++k) EXPECT_LT((problem.points[k] - points[k]).norm(), 1e-3);
  for (char c : r.inlier) EXPECT_TRUE(c);
}

// Poses 0-4 on an arc (truth), each starting x_error[i] metres off along x; pose `fixed` is fixed.
BaJob arc_job(const std::array<double, 5>& x_error, int fixed, std::vector<Pose>& truth) {
  BaJob job;
  job.problem.intrinsics = kK;
  job.options = {.iterations_first = 20, .iterations_second = 10};
  for (int i = 0; i < 5; ++i) {
    truth.push_back(pose_on_arc(i).inverse());
    const Eigen::Vector3d offset(x_error[static_cast<std::size_t>(i)], 0, 0);
    job.problem.cam_from_world.push_back(make_pose(Eigen::Matrix3d::Identity(), offset) * truth.back());
    job.problem.pose_fixed.push_back(i == fixed ? 1 : 0);
  }
  return job;
}

// An exact stereo observation of point `point` from a camera at cam_from_world.
void observe(BaJob& job, int pose, int point, const Pose& cam_from_world) {
  const Eigen::Vector3d pred = project_stereo(kK, cam_from_world * job.problem.points[static_cast<std::size_t>(point)]);
  job.problem.observations.push_back({pose, point, pred.head<2>(), pred.z(), 1.0});
}

// Poses 0-3 on an arc see 200 points (exact pixels); pose 0 is fixed, 1-3 start 2 mm
// off. Pose 4, at its true pose, sees 30 points of its own and 10 of the 200 with
// pixels of a pose `pull` metres away along x (landmarks on a person who moved): only
// those 10 tie it to the others, as for a keyframe made while a person fills the view.
BaJob weakly_tied_job(double pull, std::vector<Pose>& truth) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  BaJob job = arc_job({0.0, 0.002, 0.002, 0.002, 0.0}, 0, truth);
  const Pose pulled = make_pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(pull, 0, 0)) * truth[4];
  for (int k = 0; k < 230; ++k) {
    job.problem.points.emplace_back(u(rng) * 1.5, u(rng), 2.5 + u(rng));
    if (k < 200) {
      for (int i = 0; i < 4; ++i) observe(job, i, k, truth[static_cast<std::size_t>(i)]);
    } else {
      observe(job, 4, k, truth[4]);
    }
    if (k < 10) observe(job, 4, k, pulled);
  }
  return job;
}

double centre_error(const Pose& a, const Pose& b) { return camera_pose_change(a, b).centre_distance; }

TEST(LocalBundleAdjustment, PullsAWeaklyTiedKeyframeWithoutTheBound) {
  std::vector<Pose> truth;
  BaJob job = weakly_tied_job(0.10, truth);
  BaResult result;
  EXPECT_EQ(solve_local_ba(job, with_max_shift(1.0), result).held, 0);
  EXPECT_GT(centre_error(job.problem.cam_from_world[4], truth[4]), 0.05);
}

TEST(LocalBundleAdjustment, HoldsAKeyframeItWouldMoveTooFar) {
  std::vector<Pose> truth;
  BaJob job = weakly_tied_job(0.10, truth);
  BaResult result;
  EXPECT_EQ(solve_local_ba(job, with_max_shift(0.03), result).held, 1);
  EXPECT_TRUE(job.problem.pose_fixed[4]);
  EXPECT_LT(centre_error(job.problem.cam_from_world[4], truth[4]), 1e-9);
  for (std::size_t i = 1; i < 4; ++i) EXPECT_LT(centre_error(job.problem.cam_from_world[i], truth[i]), 1e-4);
}

TEST(LocalBundleAdjustment, MovesKeyframesWithinTheBound) {
  std::vector<Pose> truth;
  BaJob job = weakly_tied_job(0.0, truth);
  BaResult result;
  EXPECT_EQ(solve_local_ba(job, with_max_shift(0.03), result).held, 0);
  for (std::size_t i = 0; i < 5; ++i) EXPECT_LT(centre_error(job.problem.cam_from_world[i], truth[i]), 1e-4);
}

// The keyframe being mapped (pose 0, as prepare_local_ba orders it) was tracked
// `tracking_error` metres off along x; it and poses 1-4 (1 fixed, at their true poses)
// see the same 200 points with exact pixels.
BaJob keyframe_off_its_pose_job(double tracking_error, std::vector<Pose>& truth) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  BaJob job = arc_job({tracking_error, 0.0, 0.0, 0.0, 0.0}, 1, truth);
  for (int k = 0; k < 200; ++k) {
    job.problem.points.emplace_back(u(rng) * 1.5, u(rng), 2.5 + u(rng));
    for (int i = 0; i < 5; ++i) observe(job, i, k, truth[static_cast<std::size_t>(i)]);
  }
  return job;
}

TEST(LocalBundleAdjustment, RefusesTheKeyframeBeingMappedWhenItWouldMoveItTooFar) {
  std::vector<Pose> truth;
  BaJob job = keyframe_off_its_pose_job(0.10, truth);
  const std::vector<Pose> before = job.problem.cam_from_world;
  BaResult result;
  const LocalBaOutcome outcome = solve_local_ba(job, with_max_shift(0.03), result);
  EXPECT_TRUE(outcome.keyframe_refused);
  EXPECT_EQ(outcome.held, 0);
  EXPECT_NEAR(outcome.keyframe_change.centre_distance, 0.10, 0.005);  // the BA would have put it back
  for (std::size_t i = 0; i < 5; ++i) EXPECT_LT(centre_error(job.problem.cam_from_world[i], before[i]), 1e-12);
}

TEST(LocalBundleAdjustment, CorrectsTheKeyframeBeingMappedWithinTheBound) {
  std::vector<Pose> truth;
  BaJob job = keyframe_off_its_pose_job(0.01, truth);
  BaResult result;
  const LocalBaOutcome outcome = solve_local_ba(job, with_max_shift(0.03), result);
  EXPECT_FALSE(outcome.keyframe_refused);
  EXPECT_EQ(outcome.held, 0);
  for (std::size_t i = 0; i < 5; ++i) EXPECT_LT(centre_error(job.problem.cam_from_world[i], truth[i]), 1e-4);
}

TEST(PoseGraph, ClosesAKnownLoop) {
  // A square loop of 8 poses with a drifting odometry and one exact loop edge.
  const int n = 8;
  std::vector<Pose> truth;
  for (int i = 0; i < n; ++i) {
    Vector6d xi;
    xi << std::cos(2 * M_PI * i / n), std::sin(2 * M_PI * i / n), 0.0, 0.0, 0.0, 2 * M_PI * i / n;
    truth.push_back(se3_exp(xi));
  }
  std::vector<PoseGraphEdge> edges;
  Vector6d drift;
  drift << 0.02, -0.01, 0.0, 0.0, 0.0, 0.01;
  for (int i = 0; i + 1 < n; ++i) {
    edges.push_back({i, i + 1, truth[static_cast<std::size_t>(i)].inverse() * truth[static_cast<std::size_t>(i + 1)], 1.0});
  }
  edges.push_back({n - 1, 0, truth[n - 1].inverse() * truth[0], 1.0});
  // Initial guess: odometry integrated with a drift.
  std::vector<Pose> estimate{truth[0]};
  for (int i = 1; i < n; ++i) estimate.push_back(estimate.back() * edges[static_cast<std::size_t>(i - 1)].from_from_to * se3_exp(drift));
  std::vector<char> fixed(n, 0);
  fixed[0] = 1;
  const double before = (estimate[n - 1].translation() - truth[n - 1].translation()).norm();
  optimize_pose_graph(estimate, fixed, edges);
  for (int i = 0; i < n; ++i) {
    EXPECT_LT((estimate[static_cast<std::size_t>(i)].translation() - truth[static_cast<std::size_t>(i)].translation()).norm(), 1e-3);
  }
  EXPECT_GT(before, 0.01);  // the drift was real
}

}  // namespace
}  // namespace orslam::slam
