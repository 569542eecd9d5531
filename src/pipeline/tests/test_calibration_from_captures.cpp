// `orslam run --calibrate DIR`: the run calibrates X and Y from checkerboard captures of
// its rig first and fuses with that calibration (calibration_from_captures.h).
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "core/error.h"
#include "core/testing/process_scratch.h"
#include "core/text_parse.h"
#include "io/rig.h"
#include "pipeline/pipeline.h"
#include "sim/simulate.h"

namespace orslam::pipeline {
namespace {

const std::filesystem::path& scratch() { return test::process_scratch("calibration_from_captures"); }

sim::SimOptions quiet_options(const std::string& preset, int frames) {
  sim::SimOptions o;
  o.preset = preset;
  o.frames = frames;
  o.seed = 23;  // the same seed: the same rig (X, Y) in both simulations
  o.width = 640;
  o.height = 480;
  o.quiet = true;
  o.texture_dir = std::filesystem::path(ORSLAM_SHARED_DATA) / "textures";
  return o;
}

TEST(CalibrationFromCaptures, RunCalibratesFromTheCapturesFirstAndFusesWithIt) {
  const std::filesystem::path sequence = scratch() / "sequence", captures = scratch() / "captures";
  sim::simulate(quiet_options("dynamic", 30), sequence);
  sim::SimOptions capture_options = quiet_options("calibration", 1);
  capture_options.calibration_captures = 15;
  sim::simulate(capture_options, captures);
  // One capture the OP camera saw nothing in: left out, with a warning.
  cv::imwrite((captures / "calibration" / "op" / "003.png").string(), cv::Mat(480, 640, CV_8U, cv::Scalar(128)));

  RunRequest request;
  request.rig = sequence;
  request.out = scratch() / "run";
  request.options.sequential = true;
  request.options.segmenter.kind = SegmenterKind::ground_truth;
  request.quiet = true;
  request.calibrate = CalibrationCaptures{.dir = captures, .board = "", .square = 0.0};
  const nlohmann::json m = run_pipeline(request);

  const std::filesystem::path file = request.out / "calibration.yaml";
  ASSERT_TRUE(std::filesystem::exists(file));
  const RigExtrinsics written = read_rig_calibration(file).poses;
  ASSERT_TRUE(written.X_cam_op_from_op && written.Y_cam_base_from_base);
  const nlohmann::json& from = m["calibrated_from"];
  EXPECT_EQ(from["captures"].get<int>(), 15);
  EXPECT_EQ(from["hand_eye_captures"].get<int>(), 14);
  EXPECT_GE(from["y_captures"].get<int>(), 3);
  EXPECT_GT(m["timing"]["calibration_s"].get<double>(), 0.0);
  for (const char* pose : {"X_cam_op_from_op", "Y_cam_base_from_base"}) {
    SCOPED_TRACE(pose);
    const nlohmann::json& c = m["calibration"][pose];
    EXPECT_EQ(c["source"].get<std::string>(), file.string());
    EXPECT_LT(c["error_mm"].get<double>(), 2.0);
    EXPECT_LT(c["error_deg"].get<double>(), 0.1);
  }
  for (const char* cam : {"base", "op"}) EXPECT_GT(m["cameras"][cam]["dice"]["fused"]["mean"].get<double>(), 0.85) << cam;
  const std::string log = read_text_file(request.out / "run.log");
  EXPECT_NE(log.find("warning: calibration: op capture 003 left out: "), std::string::npos) << log;
  EXPECT_NE(log.find("calibrated: X from 14 of 15 captures"), std::string::npos) << log;
  EXPECT_EQ(log.find("fusing with the ground-truth one"), std::string::npos) << "the captures' calibration, not the truth";
}

TEST(CalibrationFromCaptures, CapturesThatAreNotThereNameTheFile) {
  const std::filesystem::path sequence = scratch() / "no_captures";
  sim::simulate(quiet_options("dynamic", 2), sequence);
  RunRequest request;
  request.rig = sequence;
  request.out = scratch() / "run_without_captures";
  request.quiet = true;
  request.calibrate = CalibrationCaptures{.dir = sequence, .board = "", .square = 0.0};
  try {
    run_pipeline(request);
    FAIL() << "a run without captures to calibrate from went on";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find((sequence / "calibration" / "captures.txt").string()), std::string::npos) << e.what();
  }
  request.calibration = sequence / "rig.yaml";
  EXPECT_THROW(run_pipeline(request), ConfigError) << "a calibration file and captures both";
  // Captures of a rig whose OP camera has another name: not this rig's.
  const std::filesystem::path other = scratch() / "other_rig";
  std::filesystem::create_directories(other);
  RigConfig config = read_rig_yaml(sequence / "rig.yaml");
  config.cameras[1].name = "arm";
  write_rig_yaml(other / "rig.yaml", config);
  request.calibration.clear();
  request.calibrate->dir = other;
  try {
    run_pipeline(request);
    FAIL() << "captures of other cameras were calibrated from";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find((other / "rig.yaml").string() + ": its cameras (base on base, arm on op)"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace orslam::pipeline
