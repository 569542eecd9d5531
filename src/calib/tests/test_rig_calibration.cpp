#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "calib/rig_calibration.h"
#include "core/error.h"
#include "synthetic_rig.h"
#include "core/testing/process_scratch.h"

namespace orslam::calib {
namespace {

const std::filesystem::path& tmp() { return test::process_scratch("calib"); }

RigCalibrationOptions options_for(const testing::SyntheticRigTruth& truth, bool refine) {
  RigCalibrationOptions o;
  o.detection.board = truth.board;
  o.hand_eye.refine = refine;
  return o;
}

TEST(RigCalibration, NoiseFreeRendersGiveXAndYWithin1mmAnd005deg) {
  const auto dir = tmp() / "rig_clean";
  const testing::SyntheticRigTruth truth = testing::write_synthetic_rig(dir, {});
  const RigConfig config = read_rig_yaml(dir / "rig.yaml");
  for (bool refine : {false, true}) {
    const RigCalibrationResult r = calibrate_rig(dir, config, options_for(truth, refine));
    EXPECT_EQ(r.hand_eye.used.size(), 12u);
    ASSERT_TRUE(r.Y.has_value());
    const PoseResidual ex = pose_error(r.hand_eye.cam_from_hand, truth.X_cam_op_from_op);
    const PoseResidual ey = pose_error(*r.Y, truth.Y_cam_base_from_base);
    EXPECT_LT(ex.translation_mm, 1.0) << "refine " << refine;
    EXPECT_LT(ex.rotation_deg, 0.05) << "refine " << refine;
    EXPECT_LT(ey.translation_mm, 1.0) << "refine " << refine;
    EXPECT_LT(ey.rotation_deg, 0.05) << "refine " << refine;
    EXPECT_LT(r.hand_eye.mean_chain_rms_px, 0.3);
    std::printf("clean refine=%d: X %.3f mm %.4f deg, Y %.3f mm %.4f deg, chain %.3f px\n", refine, ex.translation_mm,
                ex.rotation_deg, ey.translation_mm, ey.rotation_deg, r.hand_eye.mean_chain_rms_px);
  }
}

TEST(RigCalibration, SensorNoiseGivesXAndYWithin3mmAnd02deg) {
  const auto dir = tmp() / "rig_noisy";
  testing::SyntheticRigOptions o;
  o.pixel_noise = 6.0;
  o.blur_sigma = 0.8;
  o.seed = 4;
  const testing::SyntheticRigTruth truth = testing::write_synthetic_rig(dir, o);
  const RigCalibrationResult r = calibrate_rig(dir, read_rig_yaml(dir / "rig.yaml"), options_for(truth, true));
  ASSERT_TRUE(r.Y.has_value());
  const PoseResidual ex = pose_error(r.hand_eye.cam_from_hand, truth.X_cam_op_from_op);
  const PoseResidual ey = pose_error(*r.Y, truth.Y_cam_base_from_base);
  EXPECT_LT(ex.translation_mm, 3.0);
  EXPECT_LT(ex.rotation_deg, 0.2);
  EXPECT_LT(ey.translation_mm, 3.0);
  EXPECT_LT(ey.rotation_deg, 0.2);
  std::printf("noisy refined: X %.3f mm %.4f deg, Y %.3f mm %.4f deg\n", ex.translation_mm, ex.rotation_deg,
              ey.translation_mm, ey.rotation_deg);
}

TEST(RigCalibration, ReportsAndSkipsBadCaptures) {
  const auto dir = tmp() / "rig_bad";
  const testing::SyntheticRigTruth truth = testing::write_synthetic_rig(dir, {.captures = 6});
  cv::imwrite((dir / "calibration" / "op" / "001.png").string(), cv::Mat(480, 640, CV_8U, cv::Scalar(128)));
  std::filesystem::remove(dir / "calibration" / "op" / "002.png");
  std::ofstream(dir / "calibration" / "op" / "000.png") << "not a png";
  const RigCalibrationResult r = calibrate_rig(dir, read_rig_yaml(dir / "rig.yaml"), options_for(truth, false));
  EXPECT_EQ(r.hand_eye.used.size(), 3u);
  EXPECT_NE(r.op_detections[0].rejected.find("cannot read image"), std::string::npos);
  EXPECT_NE(r.op_detections[1].rejected.find("board not found"), std::string::npos);
  EXPECT_NE(r.op_detections[2].rejected.find("no image"), std::string::npos);
  std::filesystem::remove(dir / "calibration" / "op" / "003.png");
  try {
    calibrate_rig(dir, read_rig_yaml(dir / "rig.yaml"), options_for(truth, false));
    FAIL() << "X from 2 captures";
  } catch (const DegenerateInputError& e) {
    // Why the captures were left out, not only that too few remain.
    EXPECT_NE(std::string(e.what()).find("'op' left out 4 of 6 captures"), std::string::npos) << e.what();
  }
}

// The BASE camera saw the board in no capture: X is still calibrated, without Y.
TEST(RigCalibration, XWithoutYWhereTheBaseCameraSawNoBoard) {
  const auto dir = tmp() / "rig_no_base";
  const testing::SyntheticRigTruth truth = testing::write_synthetic_rig(dir, {.captures = 6});
  for (const auto& entry : std::filesystem::directory_iterator(dir / "calibration" / "base")) {
    cv::imwrite(entry.path().string(), cv::Mat(480, 640, CV_8U, cv::Scalar(128)));
  }
  const RigCalibrationResult r = calibrate_rig(dir, read_rig_yaml(dir / "rig.yaml"), options_for(truth, true));
  EXPECT_FALSE(r.Y.has_value());
  EXPECT_EQ(r.hand_eye.used.size(), 6u);
  EXPECT_LT(pose_error(r.hand_eye.cam_from_hand, truth.X_cam_op_from_op).translation_mm, 1.0);
}

}  // namespace
}  // namespace orslam::calib
