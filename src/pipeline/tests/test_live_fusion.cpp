// The live run's fusion: a keyframe is fused once every camera has tracked past it and
// integrated its own keyframes up to it, with the poses tracking reported.
#include <chrono>
#include <thread>

#include <gtest/gtest.h>

#include "core/error.h"
#include "geometry/se3.h"
#include "pipeline/live_fusion.h"

namespace orslam::pipeline {
namespace {

Pose pose(double rx, double ry, double rz, double x, double y, double z) {
  return make_pose(so3_exp(Eigen::Vector3d(rx, ry, rz)), Eigen::Vector3d(x, y, z));
}

// A BASE and an OP camera on a robot standing in the room (base = room), each with a
// SLAM world of its own, seeing the two ends of a 1.0 x 0.5 m table top 0.905 m above
// the floor: BASE the first 0.6 m, OP the last.
class LiveFusionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    sequence.config.cameras = {{"base", {}, Mount::base}, {"op", {}, Mount::op}};
    for (const RigCamera& camera : sequence.config.cameras) sequence.streams.push_back({camera, {}, {}});
    calibration.Y_cam_base_from_base = pose(2.2, 0.0, 0.0, 0.0, 0.5, 1.5);
    calibration.X_cam_op_from_op = pose(-0.3, 0.1, 0.2, 0.0, 0.05, 0.1);
    for (int i = 0; i <= 30; ++i) sequence.kinematics.push_back({0.1 * i, op_from_base});
    options.fusion.label_evidence.enabled = false;  // the steps below carry no depth images
    options.background_priority = ThreadPriority{};  // the fusion thread's: not starved beside other tests
    // At the 10 mm voxels' centres: both clouds fall into the same voxels despite rounding.
    for (double x = 0.005; x < 1.0; x += 0.01) {
      for (double y = 0.005; y < 0.5; y += 0.01) table_room.emplace_back(x, y, 0.905f);
    }
    live = std::make_unique<LiveFusion>(sequence, calibration, options, &clock);
  }
  CameraObserver& base() { return live->camera(0); }
  CameraObserver& op() { return live->camera(1); }
  // Camera c's pose in its SLAM world (the robot stands still).
  Pose world_from_cam(std::size_t c) const {
    const Pose cam_from_room = c == 0 ? *calibration.Y_cam_base_from_base : *calibration.X_cam_op_from_op * op_from_base;
    return world_from_room[c] * cam_from_room.inverse();
  }
  // The part of the table camera c sees, in the room.
  recon::Points seen_by(std::size_t c) const {
    recon::Points seen;
    for (const Eigen::Vector3f& p : table_room) {
      if (c == 0 ? p.x() < 0.6f : p.x() > 0.4f) seen.push_back(p);
    }
    return seen;
  }
  // Camera c's map after a keyframe at t: its part of the table in its SLAM world.
  KeyframeStep step(std::size_t c, double t) const {
    KeyframeStep s;
    s.timestamp = t;
    s.world_from_cam = world_from_cam(c);
    s.update.world_from_cam_refined = s.world_from_cam;
    s.cloud = std::make_shared<const recon::Points>(recon::transform_points(world_from_room[c], seen_by(c)));
    const Eigen::Vector3f up = world_from_room[c].rotation().cast<float>() * Eigen::Vector3f::UnitZ();
    s.normals = std::make_shared<const recon::Normals>(s.cloud->size(), up);
    s.cloud_points = s.cloud->size();
    return s;
  }
  // Camera c's frames from `from` to `to` (10 Hz), tracked.
  void track(std::size_t c, double from, double to) {
    for (double t = from; t <= to + 1e-9; t += 0.1) live->camera(c).frame_done(t, world_from_cam(c), false);
  }
  // A keyframe of camera c at t, announced by tracking and integrated.
  void keyframe(std::size_t c, double t) {
    live->camera(c).frame_done(t, world_from_cam(c), true);
    const KeyframeStep s = step(c, t);
    live->camera(c).keyframe_done(t, &s);
  }
  // Waits (up to 10 s) until the fusion has taken every keyframe ready but `left`.
  void wait_until_taken(std::size_t left = 0) {
    for (int i = 0; i < 1000 && live->waiting() > left; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    ASSERT_EQ(live->waiting(), left);
  }
  // OP tracked up to 0.9 s, BASE with keyframes at 1.0 and 1.5 s: both wait for OP.
  void base_ahead_of_op() {
    track(1, 0.0, 0.9);
    keyframe(0, 1.0);
    keyframe(0, 1.5);
  }

  RigSequence sequence;
  RigExtrinsics calibration;
  PipelineOptions options;
  const Pose op_from_base = pose(0.0, 0.3, 0.0, 0.5, 0.0, -1.0);
  const Pose world_from_room[2] = {pose(0.5, 0.1, 0.0, 1.0, 2.0, 0.0), pose(-0.2, 0.4, 1.0, 0.0, -1.0, 0.5)};
  recon::Points table_room;
  // Every frame arrived 10 s ago: latencies are positive.
  const LiveClock clock{std::chrono::steady_clock::now() - std::chrono::seconds(10), 0.0};
  std::unique_ptr<LiveFusion> live;
};

TEST_F(LiveFusionTest, AKeyframeWaitsUntilEveryCameraHasTrackedPastIt) {
  base_ahead_of_op();
  EXPECT_EQ(live->waiting(), 2u);  // op has not reached 1.0 s
  op().frame_done(0.95, world_from_cam(1), true);
  track(1, 1.05, 1.25);
  EXPECT_EQ(live->waiting(), 2u);  // op's keyframe at 0.95 s is not integrated yet
  op().keyframe_done(0.95, nullptr);  // it added nothing (say, the frame could not be segmented)
  wait_until_taken(1);  // the keyframe at 1.0 s; the one at 1.5 s waits for op
  const std::vector<FusionStep> fused = live->finish();
  // What still waits is left to the run's final fusion.
  ASSERT_EQ(fused.size(), 1u);
  EXPECT_EQ(fused[0].camera, "base");
  EXPECT_DOUBLE_EQ(fused[0].timestamp, 1.0);
  EXPECT_TRUE(fused[0].fused);
  EXPECT_EQ(fused[0].camera_points, (std::vector<std::size_t>{seen_by(0).size(), 0}));
  ASSERT_TRUE(fused[0].latency_ms);
  EXPECT_GT(*fused[0].latency_ms, 0.0);
}

TEST_F(LiveFusionTest, TheCamerasAreFusedWithTheirTrackedPosesInTheBaseFrame) {
  track(1, 0.0, 0.4);
  keyframe(1, 0.5);
  track(0, 0.0, 0.9);  // op's keyframe is ready
  wait_until_taken();
  keyframe(0, 1.0);
  track(1, 0.6, 1.2);  // base's is
  wait_until_taken();
  const std::vector<FusionStep> fused = live->finish();
  ASSERT_EQ(fused.size(), 2u);
  EXPECT_EQ(fused[0].camera, "op");
  EXPECT_EQ(fused[0].camera_points, (std::vector<std::size_t>{0, seen_by(1).size()}));
  EXPECT_EQ(fused[1].camera, "base");
  EXPECT_EQ(fused[1].camera_points, (std::vector<std::size_t>{seen_by(0).size(), seen_by(1).size()}));
  for (const FusionStep& f : fused) {
    // The table's top 0.905 m up in the base frame.
    ASSERT_TRUE(f.table) << f.camera;
    EXPECT_GT(f.table->normal.z(), 0.999) << f.camera;
    EXPECT_NEAR(-f.table->offset, 0.905, 0.002) << f.camera;
  }
  // OP's end of the table alone, then both ends joined where they overlap: the whole
  // table's 10 mm voxels once each.
  EXPECT_NEAR(fused[0].table->size.x(), 0.6, 0.02);
  EXPECT_NEAR(fused[1].table->size.x(), 1.0, 0.02);
  EXPECT_NEAR(static_cast<double>(fused[1].fused_points), static_cast<double>(table_room.size()),
              0.02 * static_cast<double>(table_room.size()));
}

TEST_F(LiveFusionTest, OfKeyframesReadyTogetherOnlyTheLatestIsFused) {
  base_ahead_of_op();
  op().frame_done(1.6, world_from_cam(1), false);  // both ready at once
  wait_until_taken();
  const std::vector<FusionStep> fused = live->finish();
  ASSERT_EQ(fused.size(), 1u);
  EXPECT_DOUBLE_EQ(fused[0].timestamp, 1.5);
}

// Over hours a live run would pile up every step's cloud: once a keyframe is fused, the
// steps that no later fusion takes (older than each camera's last max_views up to it) go.
TEST_F(LiveFusionTest, LetsGoOfTheStepsNoLaterFusionTakes) {
  live.reset();
  options.fusion_max_views_per_camera = 2;
  live = std::make_unique<LiveFusion>(sequence, calibration, options, &clock);
  std::vector<std::shared_ptr<const recon::Points>> clouds;  // BASE's, one per keyframe
  track(1, 0.0, 2.0);
  for (int k = 1; k <= 4; ++k) {
    const double t = 0.4 * k;
    base().frame_done(t, world_from_cam(0), true);
    const KeyframeStep s = step(0, t);
    clouds.push_back(s.cloud);
    base().keyframe_done(t, &s);
    wait_until_taken();
  }
  const std::vector<FusionStep> fused = live->finish();
  ASSERT_EQ(fused.size(), 4u);
  for (const FusionStep& f : fused) {
    ASSERT_TRUE(f.table);
    EXPECT_NEAR(f.table->size.x(), 0.6, 0.02);  // each fusion had BASE's cloud
  }
  // The fusion at 1.6 s took the keyframes at 1.2 and 1.6 s: the two before are let go.
  EXPECT_EQ(clouds[0].use_count(), 1);
  EXPECT_EQ(clouds[1].use_count(), 1);
  EXPECT_GT(clouds[2].use_count(), 1);
  EXPECT_GT(clouds[3].use_count(), 1);
}

// A fusion that fails stops the thread; finish() reports it rather than a partial result.
TEST_F(LiveFusionTest, AFailedFusionIsRethrownByFinish) {
  base().frame_done(1.0, world_from_cam(0), true);
  KeyframeStep broken = step(0, 1.0);
  broken.normals = std::make_shared<const recon::Normals>(3, Eigen::Vector3f::UnitZ());  // 3 normals for 3000 points
  base().keyframe_done(1.0, &broken);
  keyframe(0, 1.5);
  track(1, 0.0, 1.2);
  wait_until_taken(1);
  EXPECT_THROW(live->finish(), DegenerateInputError);
}

}  // namespace
}  // namespace orslam::pipeline
