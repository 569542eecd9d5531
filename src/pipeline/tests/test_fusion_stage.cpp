#include <gtest/gtest.h>

#include "geometry/se3.h"
#include "pipeline/fusion_stage.h"

namespace orslam::pipeline {
namespace {

Pose pose(double rx, double ry, double rz, double x, double y, double z) {
  return make_pose(so3_exp(Eigen::Vector3d(rx, ry, rz)), Eigen::Vector3d(x, y, z));
}

// The robot base drives through the room and the OP link swings; every camera's SLAM
// world is an arbitrary frame of the room. A camera's pose found through another
// camera, the calibration and the kinematics equals its true pose in its own world.
class RigPoseTest : public ::testing::Test {
 protected:
  void SetUp() override {
    sequence.config.cameras = {{"base", {}, Mount::base}, {"op", {}, Mount::op}, {"base2", {}, Mount::base}};
    calibration.Y_cam_base_from_base = pose(0.1, -0.2, 0.3, 0.2, 0.0, 1.2);
    calibration.X_cam_op_from_op = pose(-0.3, 0.1, 0.2, 0.0, 0.05, 0.1);
    calibration.cam_from_mount["base2"] = pose(0.2, 0.2, -0.1, -0.3, 0.1, 1.0);
    for (int i = 0; i <= 100; ++i) {
      const double t = 0.02 * i;
      sequence.kinematics.push_back({t, op_from_base(t)});
    }
    cameras.resize(3);
    for (std::size_t c = 0; c < 3; ++c) {
      cameras[c].name = sequence.config.cameras[c].name;
      for (int i = 0; i <= 60; ++i) {
        const double t = 0.01 + 0.03 * i;
        cameras[c].trajectory.push_back({t, true_world_from_cam(c, t)});
      }
    }
    fused.timestamp = 1.8;
    for (std::size_t c = 0; c < 3; ++c) {
      fused.global_from_world.push_back(base_from_room(fused.timestamp) * world_from_room[c].inverse());
    }
  }
  static Pose base_from_room(double t) { return pose(0.0, 0.0, 0.2 * t, -0.3 * t, 0.1 * t * t, 0.0); }
  static Pose op_from_base(double t) { return pose(0.3 * t, -0.2 * t, 0.1, 0.5 - 0.1 * t, 0.2, 0.9 + 0.05 * t); }
  Pose cam_from_room(std::size_t c, double t) const {
    const Pose base = base_from_room(t);
    if (c == 0) return *calibration.Y_cam_base_from_base * base;
    if (c == 1) return *calibration.X_cam_op_from_op * op_from_base(t) * base;
    return calibration.cam_from_mount.at("base2") * base;
  }
  Pose true_world_from_cam(std::size_t c, double t) const { return world_from_room[c] * cam_from_room(c, t).inverse(); }

  RigSequence sequence;
  RigExtrinsics calibration;
  std::vector<CameraResult> cameras;
  FusedMap fused;
  const Pose world_from_room[3] = {pose(0.5, 0.1, 0.0, 1.0, 2.0, 0.0), pose(-0.2, 0.4, 1.0, 0.0, -1.0, 0.5),
                                   pose(0.0, 0.0, -0.7, 3.0, 0.0, 0.2)};
};

void expect_same_pose(const Pose& a, const Pose& b) {
  EXPECT_LT((a.translation() - b.translation()).norm(), 1e-6);
  EXPECT_LT(rotation_angle(a.rotation() * b.rotation().transpose()), 1e-6);
}

TEST_F(RigPoseTest, ALostCameraTakesItsPoseFromAnotherCamera) {
  // Frame times between the others' poses (interpolated) and on one of them.
  for (const double t : {0.5, 1.003, 1.31}) {
    for (std::size_t c = 0; c < 3; ++c) {
      const std::optional<Pose> found = world_from_camera_by_rig(sequence, calibration, cameras, fused, c, t);
      ASSERT_TRUE(found) << "camera " << c << " at " << t;
      // Poses interpolated on the other camera's trajectory: exact up to its curvature.
      EXPECT_LT((found->translation() - true_world_from_cam(c, t).translation()).norm(), 2e-4) << c << " " << t;
    }
  }
  // On a frame of the other camera (no interpolation) the pose is exact.
  cameras[0].trajectory = {{1.0, true_world_from_cam(0, 1.0)}};
  cameras[2].trajectory.clear();
  expect_same_pose(*world_from_camera_by_rig(sequence, calibration, cameras, fused, 1, 1.0), true_world_from_cam(1, 1.0));
}

// The OP camera lost for 0.6 s while the base drives and the link swings: its world is
// placed in the base frame by interpolating between the poses in the base frame its
// tracked frames on either side give (each with the kinematics then), and so places the
// BASE camera lost at the same time: 7.9 mm off the truth in the middle of the gap
// (the base's acceleration), where interpolating the camera's own pose across the gap
// and taking the kinematics at t missed by 12.7 mm.
TEST_F(RigPoseTest, ACameraLostForAWhileStillPlacesItsWorld) {
  for (std::size_t c = 0; c < 2; ++c) {
    std::erase_if(cameras[c].trajectory, [](const StampedPose& p) { return p.timestamp > 0.7 && p.timestamp < 1.3; });
  }
  cameras[2].trajectory.clear();
  const double t = 1.0;
  const std::optional<Pose> base_from_world = base_from_world_at(Mount::op, calibration.X_cam_op_from_op, sequence.kinematics,
                                                                 cameras[1].trajectory, t);
  ASSERT_TRUE(base_from_world);
  const Pose truth = base_from_room(t) * world_from_room[1].inverse();
  EXPECT_LT((base_from_world->translation() - truth.translation()).norm(), 0.01);
  const std::optional<Pose> base_cam = world_from_camera_by_rig(sequence, calibration, cameras, fused, 0, t);
  ASSERT_TRUE(base_cam);
  EXPECT_LT((base_cam->translation() - true_world_from_cam(0, t).translation()).norm(), 0.01);
  // Beyond 0.1 s past a camera's last tracked frame its world has no place.
  cameras[1].trajectory.resize(10);  // up to t = 0.28
  EXPECT_FALSE(base_from_world_at(Mount::op, calibration.X_cam_op_from_op, sequence.kinematics, cameras[1].trajectory, 0.5));
  EXPECT_TRUE(base_from_world_at(Mount::op, calibration.X_cam_op_from_op, sequence.kinematics, cameras[1].trajectory, 0.35));
}

TEST_F(RigPoseTest, NoPoseWithoutAnotherPlacedCameraOrKinematics) {
  FusedMap unplaced = fused;
  unplaced.global_from_world[0] = std::nullopt;
  unplaced.global_from_world[2] = std::nullopt;
  EXPECT_FALSE(world_from_camera_by_rig(sequence, calibration, cameras, unplaced, 1, 1.0));  // the others have no place
  EXPECT_FALSE(world_from_camera_by_rig(sequence, calibration, cameras, unplaced, 0, 1.0));  // nor has camera 0
  EXPECT_TRUE(world_from_camera_by_rig(sequence, calibration, cameras, fused, 1, 1.0));
  EXPECT_FALSE(world_from_camera_by_rig(sequence, calibration, cameras, fused, 1, 2.5));  // beyond the kinematics
  cameras[0].trajectory.clear();
  cameras[1].trajectory.clear();
  EXPECT_FALSE(world_from_camera_by_rig(sequence, calibration, cameras, fused, 2, 1.0));  // nobody tracked
  calibration.cam_from_mount.clear();
  EXPECT_FALSE(world_from_camera_by_rig(sequence, calibration, cameras, fused, 2, 1.0));  // base2 has no place on its mount
}

// A fusion's label evidence: each camera's keyframes up to the fusion's time, the last
// max_views of them; the final fusion's, the camera's last ones.
TEST(EvidenceSteps, TheLastViewsUpToTheFusion) {
  CameraResult camera;
  for (int i = 1; i <= 5; ++i) {
    KeyframeStep step;
    step.timestamp = static_cast<double>(i);
    camera.steps.push_back(step);
  }
  using Range = std::pair<std::size_t, std::size_t>;
  EXPECT_EQ(evidence_steps(camera, 3.5, false, 2), (Range{1, 3}));
  EXPECT_EQ(evidence_steps(camera, 3.0, false, 2), (Range{1, 3}));  // a keyframe at t counts
  EXPECT_EQ(evidence_steps(camera, 3.5, false, 0), (Range{0, 3}));
  EXPECT_EQ(evidence_steps(camera, 3.5, false, 10), (Range{0, 3}));
  EXPECT_EQ(evidence_steps(camera, 0.5, false, 2), (Range{0, 0}));
  EXPECT_EQ(evidence_steps(camera, 0.5, true, 2), (Range{3, 5}));
  EXPECT_EQ(evidence_steps(CameraResult{}, 3.5, true, 2), (Range{0, 0}));
}

// The table's poses for table_poses.txt: one per time, in time order, the final fusion's
// at its own time even when other cameras' keyframes came after it.
TEST(TablePoses, OnePerTimeInOrderWithTheFinalFusionsInPlace) {
  const auto table_at = [](double x) {
    fusion::TableGeometry table;
    table.base_from_table = make_pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(x, 0.0, 0.0));
    return table;
  };
  const auto step = [](double t, bool fused, std::optional<fusion::TableGeometry> table) {
    FusionStep s;
    s.timestamp = t, s.fused = fused, s.table = std::move(table);
    return s;
  };
  FusedMap map;
  map.steps = {step(1.0, true, table_at(1.0)), step(1.0, true, table_at(2.0)),  // two cameras' keyframes at t = 1
               step(2.0, false, std::nullopt), step(3.0, true, std::nullopt), step(4.0, true, table_at(4.0))};
  map.timestamp = 3.5;
  map.table = table_at(9.0);
  const auto xs = [](const Trajectory& poses) {
    std::vector<std::pair<double, double>> out;
    for (const StampedPose& p : poses) out.emplace_back(p.timestamp, p.pose.translation().x());
    return out;
  };
  using Rows = std::vector<std::pair<double, double>>;
  EXPECT_EQ(xs(table_poses(map)), (Rows{{1.0, 2.0}, {3.5, 9.0}, {4.0, 4.0}}));
  map.timestamp = 4.0;  // the final fusion at the last keyframe's time takes its place
  EXPECT_EQ(xs(table_poses(map)), (Rows{{1.0, 2.0}, {4.0, 9.0}}));
  map.table.reset();  // no table in the final fused cloud
  EXPECT_EQ(xs(table_poses(map)), (Rows{{1.0, 2.0}, {4.0, 4.0}}));
}

}  // namespace
}  // namespace orslam::pipeline
