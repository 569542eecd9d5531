#include <gtest/gtest.h>

#include "core/error.h"
#include "io/images.h"
#include "io/intrinsics.h"
#include "io/tum_sequence.h"
#include "test_util.h"

namespace orslam {
namespace {

const std::filesystem::path kTeddy = std::filesystem::path(ORSLAM_SHARED_DATA) / "tum_fr3_teddy_head";

TEST(TumSequence, OpensSharedTeddyFrames) {
  if (!std::filesystem::exists(kTeddy)) GTEST_SKIP() << "shared data absent";
  const TumSequence seq = open_tum_sequence(kTeddy, tum_intrinsics_preset("fr3"));
  EXPECT_GE(seq.frames.size(), 190u);
  EXPECT_FALSE(seq.ground_truth.empty());
  for (const RgbdFrame& f : seq.frames) {
    EXPECT_LT(std::abs(f.timestamp - f.depth_timestamp), 0.02);
    EXPECT_TRUE(std::filesystem::exists(f.rgb)) << f.rgb;
  }
  EXPECT_DOUBLE_EQ(seq.intrinsics.depth_scale, 5000.0);
}

TEST(TumSequence, AssociatesLikeAssociatePy) {
  const std::vector<StampedFile> rgb = {{1.00, "r1"}, {1.033, "r2"}, {1.066, "r3"}, {1.2, "r4"}};
  const std::vector<StampedFile> depth = {{1.005, "d1"}, {1.040, "d2"}, {1.061, "d3"}};
  const auto frames = associate_rgb_depth(rgb, depth, 0.02);
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(frames[1].depth, "d2");
  EXPECT_EQ(frames[2].depth, "d3");
}

// Depth files read at the scale rig.yaml gives: a median outside an RGB-D sensor's range
// means a depth_scale that does not fit them (warned of; here 2 m in millimetres).
TEST(TumSequence, ADepthScaleThatDoesNotFitTheFilesIsWarnedOf) {
  const auto dir = test::scratch_dir("depth_scale");
  cv::Mat depth(48, 64, CV_16UC1, cv::Scalar(2000));
  depth(cv::Rect(0, 0, 64, 10)).setTo(0);  // no reading: not counted
  write_png(dir / "d.png", depth);
  RgbdFrame frame;
  frame.depth = dir / "d.png";
  const std::vector<RgbdFrame> frames{frame};
  EXPECT_FALSE(implausible_depth_scale(frames, 1000.0));
  const std::optional<std::string> warning = implausible_depth_scale(frames, 100.0);
  ASSERT_TRUE(warning);
  EXPECT_NE(warning->find("d.png: the median depth reads 20.00 m with depth_scale 100"), std::string::npos) << *warning;
  EXPECT_TRUE(implausible_depth_scale(frames, 10000.0));  // 0.2 m
  EXPECT_FALSE(implausible_depth_scale(frames, 5000.0));   // 0.4 m: a close view, no warning
}

TEST(Intrinsics, PresetsAndYamlRoundTrip) {
  const CameraIntrinsics fr1 = tum_intrinsics_preset("fr1");
  EXPECT_DOUBLE_EQ(fr1.camera.fx, 517.3);
  EXPECT_EQ(fr1.camera.distortion.size(), 5u);
  EXPECT_THROW(tum_intrinsics_preset("fr9"), ConfigError);
  const auto dir = test::scratch_dir("intrinsics");
  write_intrinsics_yaml(dir / "cam.yaml", fr1);
  const CameraIntrinsics back = read_intrinsics_yaml(dir / "cam.yaml");
  EXPECT_DOUBLE_EQ(back.camera.cy, fr1.camera.cy);
  EXPECT_EQ(back.camera.distortion, fr1.camera.distortion);
  EXPECT_DOUBLE_EQ(back.depth_scale, 5000.0);
}

TEST(Intrinsics, BadYamlNamesFileAndKey) {
  const auto dir = test::scratch_dir("intrinsics_bad");
  const auto missing = test::write_file(dir / "m.yaml", "width: 640\nheight: 480\nfx: 500\nfy: 500\ncx: 320\n");
  EXPECT_NE(test::input_error_of([&] { read_intrinsics_yaml(missing); }).find("m.yaml:1: missing key 'cy'"),
            std::string::npos)
      << test::input_error_of([&] { read_intrinsics_yaml(missing); });
  const auto bad = test::write_file(dir / "b.yaml", "width: 640\nheight: 480\nfx: abc\nfy: 500\ncx: 320\ncy: 240\n");
  EXPECT_NE(test::input_error_of([&] { read_intrinsics_yaml(bad); }).find("b.yaml:3: bad value for 'fx'"),
            std::string::npos);
  const std::string complete = "width: 640\nheight: 480\nfx: 500\nfy: 500\ncx: 320\ncy: 240\n";
  const auto misspelt = test::write_file(dir / "k.yaml", complete + "depth_scal: 5000\n");
  EXPECT_NE(test::input_error_of([&] { read_intrinsics_yaml(misspelt); }).find("k.yaml:7: unknown key 'depth_scal'"),
            std::string::npos);
  const auto zero = test::write_file(dir / "z.yaml", complete + "depth_scale: 0\n");
  EXPECT_NE(test::input_error_of([&] { read_intrinsics_yaml(zero); }).find("z.yaml:7: 'depth_scale' = 0 must be positive"),
            std::string::npos);
  const auto syntax = test::write_file(dir / "s.yaml", "width: [640\n");
  EXPECT_NE(test::input_error_of([&] { read_intrinsics_yaml(syntax); }).find("YAML syntax error"), std::string::npos);
}

TEST(TumSequence, MissingListsAreReported) {
  const auto dir = test::scratch_dir("tum_missing");
  test::write_file(dir / "rgb.txt", "1.0 rgb/1.png\n");
  EXPECT_NE(test::input_error_of([&] { open_tum_sequence(dir, tum_intrinsics_preset("fr3")); }).find("depth.txt: file not found"),
            std::string::npos);
  test::write_file(dir / "depth.txt", "1.0 depth/1.png extra\n");
  EXPECT_NE(test::input_error_of([&] { open_tum_sequence(dir, tum_intrinsics_preset("fr3")); }).find("depth.txt:1: expected 2 columns"),
            std::string::npos);
}

}  // namespace
}  // namespace orslam
