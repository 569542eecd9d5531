// End to end on the simulator's `calibration` preset (issue 5's figures): simulate the
// captures, calibrate X and Y from the images and the kinematics, compare with the truth
// the simulator wrote under ground_truth:.
#include <gtest/gtest.h>

#include <filesystem>

#include "calib/rig_calibration.h"
#include "sim/simulate.h"
#include "core/testing/process_scratch.h"

namespace orslam::calib {
namespace {

struct Bounds {
  double mm;
  double deg;
};

// A small preset (15 captures at 640x480, one frame per camera) so that the test stays
// short; its board squares are half as many pixels as at 1280x720, a harder case.
// cameras_per_mount 2: the second BASE and OP cameras get their own poses as well.
void check_simulated_calibration(const std::string& name, bool noise, std::uint64_t seed, Bounds bounds,
                                 int cameras_per_mount) {
  const std::filesystem::path& dir = test::process_scratch("calib_sim/" + name);
  sim::SimOptions sim;
  sim.preset = "calibration";
  sim.frames = 1;
  sim.width = 640;
  sim.height = 480;
  sim.seed = seed;
  sim.calibration_captures = 15;
  sim.calibration_noise = noise;
  sim.texture_dir = std::filesystem::path(ORSLAM_SHARED_DATA) / "textures";
  sim.quiet = true;
  sim.base_cameras = sim.op_cameras = cameras_per_mount;
  const sim::SimSummary summary = sim::simulate(sim, dir);
  ASSERT_GE(summary.base_captures, 3);

  const RigConfig config = read_rig_yaml(dir / "rig.yaml");
  const RigGroundTruth& truth = *config.ground_truth;
  RigCalibrationOptions options;
  options.detection.board.cols = *truth.board_cols;
  options.detection.board.rows = *truth.board_rows;
  options.detection.board.square = *truth.square_size;
  for (bool refine : {false, true}) {
    options.hand_eye.refine = refine;
    const RigCalibrationResult r = calibrate_rig(dir, config, options);
    EXPECT_EQ(r.hand_eye.used.size(), static_cast<std::size_t>(summary.captures)) << "every OP capture is usable";
    EXPECT_EQ(r.y_capture_ids.size(), static_cast<std::size_t>(summary.base_captures));
    ASSERT_TRUE(r.Y.has_value());
    const PoseResidual ex = pose_error(r.hand_eye.cam_from_hand, *truth.X_cam_op_from_op);
    const PoseResidual ey = pose_error(*r.Y, *truth.Y_cam_base_from_base);
    EXPECT_LT(ex.translation_mm, bounds.mm) << "refine " << refine;
    EXPECT_LT(ex.rotation_deg, bounds.deg) << "refine " << refine;
    EXPECT_LT(ey.translation_mm, bounds.mm) << "refine " << refine;
    EXPECT_LT(ey.rotation_deg, bounds.deg) << "refine " << refine;
    std::printf("%s refine=%d: X %.3f mm %.4f deg, Y %.3f mm %.4f deg (%zu captures, %zu with base)\n", name.c_str(),
                refine, ex.translation_mm, ex.rotation_deg, ey.translation_mm, ey.rotation_deg, r.hand_eye.used.size(),
                r.y_capture_ids.size());
    ASSERT_EQ(r.others.size(), static_cast<std::size_t>(2 * (cameras_per_mount - 1)));
    for (const MountCameraCalibration& c : r.others) {
      ASSERT_TRUE(c.cam_from_mount) << c.camera;
      EXPECT_GE(c.capture_ids.size(), 3u) << c.camera;
      const PoseResidual e = pose_error(*c.cam_from_mount, truth.cam_from_mount.at(c.camera));
      EXPECT_LT(e.translation_mm, bounds.mm) << c.camera << " refine " << refine;
      EXPECT_LT(e.rotation_deg, bounds.deg) << c.camera << " refine " << refine;
      std::printf("  %s: %.3f mm %.4f deg (%zu captures)\n", c.camera.c_str(), e.translation_mm, e.rotation_deg,
                  c.capture_ids.size());
    }
  }
}

TEST(SimulatedRig, NoiseFreeCapturesGiveXAndYWithin1mmAnd005deg) {
  check_simulated_calibration("clean", false, 3, {1.0, 0.05}, 1);
}

// Two cameras on each mount, so the further cameras' poses are checked too.
TEST(SimulatedRig, SensorNoiseGivesXAndYWithin3mmAnd02deg) {
  check_simulated_calibration("noisy", true, 3, {3.0, 0.2}, 2);
}

}  // namespace
}  // namespace orslam::calib
