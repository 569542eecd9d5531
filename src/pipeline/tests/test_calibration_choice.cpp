#include <string>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/testing/process_scratch.h"
#include "core/text_parse.h"
#include "pipeline/calibration_choice.h"

namespace orslam::pipeline {
namespace {

const std::filesystem::path& scratch() { return test::process_scratch("calibration_choice"); }

// A rig whose rig.yaml carries a calibrated X 20 mm off the truth and no Y.
RigConfig rig() {
  RigConfig config;
  for (const Mount mount : {Mount::base, Mount::op}) {
    RigCamera cam;
    cam.name = mount == Mount::op ? "op" : "base";
    cam.intrinsics.camera = {640, 480, 500.0, 500.0, 320.0, 240.0, {}};
    cam.mount = mount;
    config.cameras.push_back(cam);
  }
  RigGroundTruth truth;
  truth.X_cam_op_from_op = make_pose(so3_exp(Eigen::Vector3d(0.1, 0.2, 0.3)), Eigen::Vector3d(0.01, 0.02, 0.3));
  truth.Y_cam_base_from_base = make_pose(so3_exp(Eigen::Vector3d(-1.2, 0.1, 0.0)), Eigen::Vector3d(0.2, 0.5, 1.1));
  config.ground_truth = truth;
  config.calibration.X_cam_op_from_op = make_pose(truth.X_cam_op_from_op->rotation(),
                                                  truth.X_cam_op_from_op->translation() + Eigen::Vector3d(0.02, 0.0, 0.0));
  return config;
}

TEST(CalibrationChoice, RigYamlBeforeGroundTruthWithAWarning) {
  const std::filesystem::path log_file = scratch() / "rig_yaml.log";
  nlohmann::json report;
  {
    RunLog log(log_file, true);
    const RigExtrinsics c = choose_calibration(rig(), {}, log, report);
    ASSERT_TRUE(c.X_cam_op_from_op && c.Y_cam_base_from_base);
    EXPECT_TRUE(c.Y_cam_base_from_base->isApprox(*rig().ground_truth->Y_cam_base_from_base));
  }
  EXPECT_EQ(report["X_cam_op_from_op"]["source"], "rig.yaml");
  EXPECT_NEAR(report["X_cam_op_from_op"]["error_mm"].get<double>(), 20.0, 1e-9);
  EXPECT_NEAR(report["X_cam_op_from_op"]["error_deg"].get<double>(), 0.0, 1e-6);
  EXPECT_EQ(report["Y_cam_base_from_base"]["source"], "ground truth");
  EXPECT_FALSE(report["Y_cam_base_from_base"].contains("error_mm"));
  EXPECT_NE(read_text_file(log_file).find("no calibration Y (cam_base_from_base): fusing with the ground-truth one"),
            std::string::npos);
}

TEST(CalibrationChoice, ACalibrationFileReplacesTheRigYamls) {
  RigConfig calibrated = rig();
  const Pose& truth_y = *calibrated.ground_truth->Y_cam_base_from_base;
  calibrated.calibration.X_cam_op_from_op = calibrated.ground_truth->X_cam_op_from_op;
  calibrated.calibration.Y_cam_base_from_base = make_pose(so3_exp(Eigen::Vector3d(0.0, 0.0, M_PI / 180.0)) * truth_y.rotation(),
                                                          truth_y.translation());
  const std::filesystem::path file = scratch() / "calibrated.yaml";
  write_rig_yaml(file, calibrated);
  RunLog log(scratch() / "file.log", true);
  nlohmann::json report;
  const RigExtrinsics c = choose_calibration(rig(), file, log, report);
  EXPECT_TRUE(c.X_cam_op_from_op->isApprox(*calibrated.ground_truth->X_cam_op_from_op));
  EXPECT_EQ(report["X_cam_op_from_op"]["source"], file.string());
  EXPECT_NEAR(report["X_cam_op_from_op"]["error_mm"].get<double>(), 0.0, 1e-9);
  EXPECT_EQ(report["Y_cam_base_from_base"]["source"], file.string());
  EXPECT_NEAR(report["Y_cam_base_from_base"]["error_deg"].get<double>(), 1.0, 1e-9);
  // A file without calibration is named in the error.
  const std::filesystem::path empty = scratch() / "uncalibrated.yaml";
  RigConfig uncalibrated = rig();
  uncalibrated.calibration = {};
  write_rig_yaml(empty, uncalibrated);
  try {
    choose_calibration(rig(), empty, log, report);
    FAIL() << "no error for a file without calibration";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(empty.string()), std::string::npos);
  }
}

// A calibration of another rig (its cameras named or mounted otherwise, or in another
// order: X and Y place the first camera on each mount) is an error naming the file.
TEST(CalibrationChoice, ACalibrationOfOtherCamerasIsAnError) {
  RunLog log(scratch() / "other_rig.log", true);
  nlohmann::json report;
  RigConfig renamed = rig();
  renamed.cameras[1].name = "arm";
  RigConfig reordered = rig();
  std::swap(reordered.cameras[0], reordered.cameras[1]);
  for (const auto& [name, other] : {std::pair{"renamed", renamed}, std::pair{"reordered", reordered}}) {
    SCOPED_TRACE(name);
    const std::filesystem::path file = scratch() / (std::string(name) + ".yaml");
    write_rig_yaml(file, other);
    try {
      choose_calibration(rig(), file, log, report);
      FAIL() << "a calibration of other cameras was taken";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(file.string() + ": its cameras ("), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("are not the rig's (base on base, op on op)"), std::string::npos) << e.what();
    }
  }
}

// A third camera on the base: its own pose from the ground truth (warned of) or from the
// file; without one, neither BASE camera has a place.
TEST(CalibrationChoice, ACameraSharingAMountTakesItsOwnPose) {
  RigConfig three = rig();
  RigCamera side = three.cameras.front();
  side.name = "side";
  three.cameras.push_back(side);
  const Pose side_truth = make_pose(so3_exp(Eigen::Vector3d(-1.0, 0.3, 0.1)), Eigen::Vector3d(-0.3, 0.4, 1.2));
  three.ground_truth->cam_from_mount["side"] = side_truth;
  const std::filesystem::path log_file = scratch() / "three.log";
  nlohmann::json report;
  {
    RunLog log(log_file, true);
    const RigExtrinsics c = choose_calibration(three, {}, log, report);
    ASSERT_EQ(c.cam_from_mount.count("side"), 1u);
    EXPECT_TRUE(c.cam_from_mount.at("side").isApprox(side_truth));
    ASSERT_TRUE(c.Y_cam_base_from_base);  // still needed: it places "base"
  }
  EXPECT_EQ(report["cameras"]["side"]["source"], "ground truth");
  EXPECT_NE(read_text_file(log_file).find("no calibration for camera 'side': fusing with the ground-truth one"),
            std::string::npos);

  RigConfig calibrated = three;
  calibrated.calibration.cam_from_mount["side"] =
      make_pose(so3_exp(Eigen::Vector3d(0.0, M_PI / 180.0, 0.0)) * side_truth.rotation(), side_truth.translation());
  const std::filesystem::path file = scratch() / "three_calibrated.yaml";
  write_rig_yaml(file, calibrated);
  RunLog log(scratch() / "three_file.log", true);
  const RigExtrinsics from_file = choose_calibration(three, file, log, report);
  EXPECT_TRUE(from_file.cam_from_mount.at("side").isApprox(calibrated.calibration.cam_from_mount.at("side")));
  EXPECT_EQ(report["cameras"]["side"]["source"], file.string());
  EXPECT_NEAR(report["cameras"]["side"]["error_deg"].get<double>(), 1.0, 1e-9);
  // A file naming a camera this rig lacks is an error naming the file.
  try {
    choose_calibration(rig(), file, log, report);
    FAIL() << "no error for a camera the rig lacks";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("the rig has no camera named 'side'"), std::string::npos) << e.what();
  }

  // Without a pose of its own, the side camera has no place; Y still places "base".
  RigConfig unplaced = three;
  unplaced.ground_truth->cam_from_mount.clear();
  const std::filesystem::path unplaced_log = scratch() / "three_unplaced.log";
  {
    RunLog unplaced_run(unplaced_log, true);
    const RigExtrinsics c = choose_calibration(unplaced, {}, unplaced_run, report);
    EXPECT_TRUE(c.cam_from_mount.empty());
    EXPECT_TRUE(c.Y_cam_base_from_base);
  }
  const std::string text = read_text_file(unplaced_log);
  EXPECT_NE(text.find("camera 'side' takes no part in the fusion: no pose of its own"), std::string::npos) << text;
  EXPECT_EQ(text.find("camera 'base' takes no part"), std::string::npos) << text;

  // With the first BASE camera's own pose given, Y places nothing and is not taken
  // from the ground truth.
  RigConfig own_poses = three;
  own_poses.ground_truth->cam_from_mount["base"] = *own_poses.ground_truth->Y_cam_base_from_base;
  const std::filesystem::path own_log = scratch() / "three_own.log";
  {
    RunLog own_run(own_log, true);
    const RigExtrinsics c = choose_calibration(own_poses, {}, own_run, report);
    EXPECT_FALSE(c.Y_cam_base_from_base);
    EXPECT_EQ(c.cam_from_mount.size(), 2u);
  }
  EXPECT_EQ(read_text_file(own_log).find("no calibration Y"), std::string::npos);
}

}  // namespace
}  // namespace orslam::pipeline
