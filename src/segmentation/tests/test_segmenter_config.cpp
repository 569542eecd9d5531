#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "core/error.h"
#include "io/frame_list.h"
#include "io/images.h"
#include "segmentation/segmenter_config.h"
#include "core/testing/process_scratch.h"

namespace orslam {
namespace {

const std::filesystem::path kData = ORSLAM_SEGMENTATION_TEST_DATA;

std::filesystem::path scratch() { return test::process_scratch("segmentation/config"); }

TEST(SegmenterConfig, DefaultsValidateAndMatchThePaper) {
  const SegmenterConfig config;
  EXPECT_NO_THROW(config.validate());
  EXPECT_EQ(config.kind, SegmenterKind::onnx);
  EXPECT_EQ(config.onnx.input_width, 256);
  EXPECT_EQ(config.onnx.input_height, 256);
  EXPECT_EQ(config.onnx.input_channel, InputChannel::ir);
  EXPECT_EQ(config.refinement.disc_radius_px, 10);
}

TEST(SegmenterConfig, ReadsYamlUnderSegmenterKeyWithRelativePaths) {
  const auto file = scratch() / "seg.yaml";
  std::ofstream(file) << "segmenter:\n"
                         "  kind: onnx\n"
                         "  onnx:\n"
                         "    model: net.onnx\n"
                         "    input_channel: rgb\n"
                         "    input_size: [128, 96]\n"
                         "    transform: linear\n"
                         "    scale: 0.00392156862745098\n"
                         "    mean: [0.485, 0.456, 0.406]\n"
                         "    std: [0.229, 0.224, 0.225]\n"
                         "    class_map: [0, 2, 1, 7]\n"
                         "  refinement:\n"
                         "    disc_radius_px: 5\n";
  const SegmenterConfig config = read_segmenter_config(file);
  EXPECT_EQ(config.onnx.model, scratch() / "net.onnx");
  EXPECT_EQ(config.onnx.input_channel, InputChannel::rgb);
  EXPECT_EQ(config.onnx.transform, InputTransform::linear);
  EXPECT_EQ(config.onnx.input_width, 128);
  EXPECT_EQ(config.onnx.input_height, 96);
  EXPECT_EQ(config.onnx.mean.size(), 3u);
  EXPECT_EQ(config.onnx.class_map, (std::vector<int>{0, 2, 1, 7}));
  EXPECT_EQ(config.refinement.disc_radius_px, 5);
  // Round trip through the writer.
  YamlSection written(segmenter_config_to_yaml(config), file);
  const auto again = segmenter_config_from_yaml(written);
  EXPECT_EQ(again.onnx.class_map, config.onnx.class_map);
  EXPECT_EQ(again.onnx.model, config.onnx.model);
  // A relative path (as given on the command line) is written absolute: read back from a
  // file elsewhere it still names the same model (it was taken relative to that file).
  SegmenterConfig relative = config;
  relative.onnx.model = "models/net.onnx";
  YamlSection elsewhere(segmenter_config_to_yaml(relative), scratch() / "out" / "segmenter.yaml");
  EXPECT_EQ(segmenter_config_from_yaml(elsewhere).onnx.model, std::filesystem::current_path() / "models/net.onnx");
}

TEST(SegmenterConfig, BadValuesAreConfigErrors) {
  const auto file = scratch() / "bad.yaml";
  std::ofstream(file) << "kind: magic\n";  // a bad name: an error at its line
  EXPECT_THROW(read_segmenter_config(file), InputError);
  std::ofstream(file) << "kind: labels\n";  // no dir
  EXPECT_THROW(read_segmenter_config(file), ConfigError);
  std::ofstream(file) << "onnx:\n  input_channel: rgb\n  mean: [0.5, 0.5]\n";
  EXPECT_THROW(read_segmenter_config(file), ConfigError);
  std::ofstream(file) << "refinement:\n  disc_radius_px: -2\n";
  EXPECT_THROW(read_segmenter_config(file), ConfigError);
}

TEST(SegmenterConfig, MakesEachKind) {
  SegmenterConfig config;
  config.onnx.model = kData / "tiny_gray_3class.onnx";
  config.onnx.input_width = 8;
  config.onnx.input_height = 8;
  config.onnx.class_map = {0, 1, 2};
  EXPECT_EQ(make_segmenter(config)->name(), "onnx");
  config.kind = SegmenterKind::ground_truth;
  EXPECT_EQ(make_segmenter(config)->name(), "ground-truth");
  config.kind = SegmenterKind::labels;
  config.labels_dir = scratch() / "labels";
  write_png(config.labels_dir / timestamp_file_name(1.0), cv::Mat::zeros(4, 4, CV_8UC1));
  EXPECT_EQ(make_segmenter(config)->name(), "labels");
}

TEST(SegmenterConfig, SequenceWithoutTheInputChannelIsAConfigError) {
  SegmenterConfig config;
  config.onnx.model = kData / "tiny_gray_3class.onnx";
  config.onnx.input_width = 8;
  config.onnx.input_height = 8;
  config.onnx.class_map = {0, 1, 2};
  const auto segmenter = make_segmenter(config);
  RigCameraStream stream;
  stream.camera.name = "cam_base";
  RgbdFrame frame;
  frame.timestamp = 1.0;
  frame.rgb = "rgb/1.000000.png";
  stream.frames.push_back(frame);  // no IR image
  try {
    check_segmenter_inputs(*segmenter, stream);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("reads IR images but camera 'cam_base' has none"), std::string::npos)
        << e.what();
  }
  stream.frames[0].ir = "ir/1.000000.png";
  EXPECT_NO_THROW(check_segmenter_inputs(*segmenter, stream));
  // One frame without an IR entry: the camera runs, that frame is an input error of its own.
  RgbdFrame unlisted = frame;
  unlisted.timestamp = 2.0;
  stream.frames.push_back(unlisted);
  EXPECT_NO_THROW(check_segmenter_inputs(*segmenter, stream));
  try {
    load_segmenter_input(unlisted, segmenter->needs(), cv::Size(8, 8));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("ir.txt: lists no image for frame 2.000000"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace orslam
