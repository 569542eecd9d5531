// End-to-end check of the reconstruction on simulated data: per-camera semantic maps
// (Algorithm 1) from ground-truth poses and labels, fused in the robot-base frame
// (Algorithm 2) with the ground-truth X, Y and kinematics; the simulator's own table
// model (its parts as oriented boxes) is the truth the clouds are measured against.
#include <gtest/gtest.h>

#include "fusion/fusion.h"
#include "fusion/rig_frames.h"
#include "fusion/table_geometry.h"
#include "io/images.h"
#include "io/rig.h"
#include "recon/semantic_map.h"
#include "sim/scene.h"
#include "sim/tests/sim_test_data.h"

namespace orslam::fusion {
namespace {

double fraction_on_table(const recon::Points& points_world, const std::vector<sim::OrientedBox>& parts, double tolerance) {
  std::size_t near = 0;
  for (const auto& p : points_world) {
    double d = std::numeric_limits<double>::infinity();
    for (const auto& part : parts) d = std::min(d, part.distance(p.cast<double>()));
    near += d <= tolerance;
  }
  return points_world.empty() ? 0.0 : static_cast<double>(near) / static_cast<double>(points_world.size());
}

TEST(SimReconstruction, GroundTruthPosesAndLabelsGiveTheTable) {
  const sim::SimOptions options = sim::testing::small_options("static", 16, 640, 480);
  const auto& dir = sim::testing::simulated("recon_static", options);
  const RigSequence sequence = open_rig_sequence(dir);
  ASSERT_TRUE(sequence.config.ground_truth.has_value());
  // The same scene the simulator drew (world = room frame).
  sim::SceneOptions scene_options;
  scene_options.texture_dir = options.texture_dir;
  scene_options.people = options.effective_people();
  scene_options.light_scale = options.light_scale();
  const sim::OrScene scene(scene_options, options.seed);

  std::vector<CameraCloud> clouds;
  Pose world_from_base_last = Pose::Identity();
  for (const RigCameraStream& stream : sequence.streams) {
    recon::SemanticMap map(stream.camera.intrinsics.camera, stream.camera.intrinsics.depth_scale);
    const RgbdFrame* last = nullptr;
    Pose world_from_cam_last = Pose::Identity();
    for (std::size_t i = 0; i < stream.frames.size(); i += 3) {
      const RgbdFrame& frame = stream.frames[i];
      Pose world_from_cam;
      ASSERT_TRUE(interpolate_pose(stream.ground_truth, frame.timestamp, world_from_cam, 0.02));
      const cv::Mat depth = read_depth_image(frame.depth);
      const cv::Mat mask = read_label_image(frame.labels) == kOrTable;
      map.integrate(depth, mask, world_from_cam);
      last = &frame;
      world_from_cam_last = world_from_cam;
    }
    ASSERT_NE(last, nullptr);
    ASSERT_GT(map.size(), 1000u) << stream.camera.name;
    const double on_table = fraction_on_table(map.points(), scene.table_parts(), 0.01);
    EXPECT_GE(on_table, 0.95) << stream.camera.name;
    // Into the base frame at the last frame's time: X, Y and T_kin(t) from the rig's ground truth.
    const Pose op_from_base = op_from_base_at(sequence.kinematics, last->timestamp);
    const Pose base_from_world =
        fusion::base_from_world(stream.camera.mount, *sequence.config.ground_truth->of_mount(stream.camera.mount),
                                op_from_base, world_from_cam_last);
    clouds.push_back({stream.camera.name, map.points(), base_from_world, map.normals()});
    if (stream.camera.mount == Mount::base) world_from_base_last = base_from_world.inverse();
  }
  const FusionResult fused = fuse_clouds(clouds);
  ASSERT_GT(fused.points.size(), 1000u);
  EXPECT_GE(fraction_on_table(recon::transform_points(world_from_base_last, fused.points), scene.table_parts(), 0.01), 0.95);
  const TableGeometry table = estimate_table_geometry(fused.points);
  // Against the simulator's table parts (room frame, z up): the top plane lies level at
  // the height of a part's top face, and the box spans the parts the cameras saw.
  const Eigen::Vector3d up_world = world_from_base_last.rotation() * table.normal;
  EXPECT_GT(up_world.z(), std::cos(2.0 * M_PI / 180.0));
  const double top_z = (world_from_base_last * table.base_from_table).translation().z();
  double nearest_top = std::numeric_limits<double>::infinity();
  double length = 0.0;
  for (const auto& part : scene.table_parts()) {
    nearest_top = std::min(nearest_top, std::abs(part.world_from_box.translation().z() + 0.5 * part.size.z() - top_z));
    length = std::max(length, part.size.x());
  }
  EXPECT_LT(nearest_top, 0.01);
  EXPECT_NEAR(table.size.x(), length, 0.15);
}

}  // namespace
}  // namespace orslam::fusion
