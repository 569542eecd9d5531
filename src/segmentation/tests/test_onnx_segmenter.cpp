#include <filesystem>
#include <cmath>
#include <fstream>
#include <limits>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "segmentation/onnx_segmenter.h"
#include "core/testing/process_scratch.h"

namespace orslam {
namespace {

const std::filesystem::path kData = ORSLAM_SEGMENTATION_TEST_DATA;

// tiny_gray_3class.onnx (tools/make_test_networks.py): logits (v, -v, 0.5) for input v.
OnnxSegmenterOptions gray_options() {
  OnnxSegmenterOptions options;
  options.model = kData / "tiny_gray_3class.onnx";
  options.input_channel = InputChannel::ir;
  options.input_width = 8;
  options.input_height = 8;
  options.transform = InputTransform::linear;
  options.scale = 1.0 / 1000.0;  // v = (ir / 1000 - 1) / 0.5
  options.mean = {1.0};
  options.std = {0.5};
  options.class_map = {0, 1, 2};
  return options;
}

TEST(OnnxSegmenter, KnownWeightsGiveKnownLabels) {
  OnnxSegmenter segmenter(gray_options());
  // ir 2000 -> v = 2 -> index 0; ir 0 -> v = -2 -> index 1; ir 1000 -> v = 0 -> index 2.
  cv::Mat ir(8, 8, CV_16UC1, cv::Scalar(1000));
  ir(cv::Rect(0, 0, 4, 8)).setTo(2000);
  ir(cv::Rect(4, 0, 4, 2)).setTo(0);
  SegmenterInput input;
  input.ir = ir;
  input.color_size = cv::Size(8, 8);
  const cv::Mat blob = segmenter.make_blob(input);
  EXPECT_FLOAT_EQ(blob.ptr<float>(0, 0)[0], 2.0f);
  const cv::Mat logits = segmenter.forward(blob);
  ASSERT_EQ(logits.dims, 4);
  EXPECT_EQ(logits.size[1], 3);
  EXPECT_NEAR(logits.ptr<float>(0, 0)[0], 2.0f, 1e-5);
  EXPECT_NEAR(logits.ptr<float>(0, 1)[0], -2.0f, 1e-5);
  EXPECT_NEAR(logits.ptr<float>(0, 2)[0], 0.5f, 1e-5);
  const cv::Mat labels = segmenter.segment(input);
  ASSERT_EQ(labels.type(), CV_8UC1);
  EXPECT_EQ(labels.at<uchar>(5, 1), 0);
  EXPECT_EQ(labels.at<uchar>(0, 6), 1);
  EXPECT_EQ(labels.at<uchar>(5, 6), 2);
}

// A pixel whose logits are all NaN or -inf is class 0's (the tie rule), never an
// uninitialised byte; a NaN for class 0 does not stop a finite score from winning.
TEST(OnnxSegmenter, LogitsWithoutANumberGiveClassZero) {
  OnnxSegmenterOptions options = gray_options();
  options.class_map = {4, 7, 2};
  OnnxSegmenter segmenter(options);
  const int size[] = {1, 3, 2, 2};
  cv::Mat logits(4, size, CV_32F, cv::Scalar(std::nanf("")));
  for (int k = 0; k < 3; ++k) logits.ptr<float>(0, k)[1] = -std::numeric_limits<float>::infinity();
  logits.ptr<float>(0, 2)[2] = 1.0f;  // pixel (1, 0): only class index 2 scores
  const cv::Mat labels = segmenter.labels_from_logits(logits);
  EXPECT_EQ(labels.at<uchar>(0, 0), 4);
  EXPECT_EQ(labels.at<uchar>(0, 1), 4);
  EXPECT_EQ(labels.at<uchar>(1, 0), 2);
  EXPECT_EQ(labels.at<uchar>(1, 1), 4);
}

TEST(OnnxSegmenter, LogTransformCompressesIr) {
  OnnxSegmenterOptions options = gray_options();
  options.transform = InputTransform::log;
  options.scale = 0.01;
  options.mean = {2.0};
  options.std = {0.5};
  OnnxSegmenter segmenter(options);
  SegmenterInput input;
  input.ir = cv::Mat(8, 8, CV_16UC1, cv::Scalar(1000));
  input.color_size = cv::Size(8, 8);
  const cv::Mat blob = segmenter.make_blob(input);
  EXPECT_NEAR(blob.ptr<float>(0, 0)[9], (std::log(1.0 + 10.0) - 2.0) / 0.5, 1e-5);
}

TEST(OnnxSegmenter, ClassMapRelabelsOutputsAndOutputIsResizedNearest) {
  OnnxSegmenterOptions options = gray_options();
  options.class_map = {7, 2, 1};  // index 0 -> other_equipment, 1 -> human, 2 -> or_table
  OnnxSegmenter segmenter(options);
  // A 32x16 IR image (downsampled to 8x8 by area) and a 64x48 colour image.
  cv::Mat ir(16, 32, CV_16UC1, cv::Scalar(1000));
  ir(cv::Rect(0, 0, 16, 16)).setTo(2000);
  SegmenterInput input;
  input.ir = ir;
  input.color_size = cv::Size(64, 48);
  const cv::Mat labels = segmenter.segment(input);
  EXPECT_EQ(labels.size(), cv::Size(64, 48));
  EXPECT_EQ(cv::countNonZero(labels(cv::Rect(0, 0, 32, 48)) == 7), 32 * 48);
  EXPECT_EQ(cv::countNonZero(labels(cv::Rect(32, 0, 32, 48)) == 1), 32 * 48);
}

TEST(OnnxSegmenter, RgbInputIsFedInRgbOrder) {
  OnnxSegmenterOptions options;
  options.model = kData / "tiny_rgb_2class.onnx";
  options.input_channel = InputChannel::rgb;
  options.input_width = 8;
  options.input_height = 8;
  options.transform = InputTransform::linear;
  options.scale = 1.0 / 255.0;
  options.mean = {0.0, 0.0, 0.0};
  options.std = {1.0, 1.0, 1.0};
  options.class_map = {1, 2};
  OnnxSegmenter segmenter(options);
  EXPECT_TRUE(segmenter.needs().rgb);
  EXPECT_FALSE(segmenter.needs().ir);
  cv::Mat bgr(8, 8, CV_8UC3, cv::Scalar(0, 0, 200));  // red (BGR order)
  bgr(cv::Rect(0, 0, 8, 4)).setTo(cv::Scalar(200, 0, 0));  // blue top half
  SegmenterInput input;
  input.rgb = bgr;
  input.color_size = cv::Size(8, 8);
  const cv::Mat labels = segmenter.segment(input);
  EXPECT_EQ(labels.at<uchar>(1, 1), 2);  // blue > red -> index 1 -> human
  EXPECT_EQ(labels.at<uchar>(6, 1), 1);  // red > blue -> index 0 -> or_table
}

TEST(OnnxSegmenter, MissingModelIsAnInputError) {
  OnnxSegmenterOptions options = gray_options();
  options.model = kData / "no_such_model.onnx";
  try {
    OnnxSegmenter segmenter(options);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not found"), std::string::npos) << e.what();
  }
}

TEST(OnnxSegmenter, UnreadableModelIsAnInputError) {
  const std::filesystem::path& dir = test::process_scratch("segmentation");
  const auto garbage = dir / "garbage.onnx";
  std::ofstream(garbage) << "this is not a protobuf";
  OnnxSegmenterOptions options = gray_options();
  options.model = garbage;
  try {
    OnnxSegmenter segmenter(options);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("garbage.onnx"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();  // one line
  }
}

TEST(OnnxSegmenter, ClassCountMismatchIsAConfigError) {
  OnnxSegmenterOptions options = gray_options();
  options.class_map = {0, 1};
  try {
    OnnxSegmenter segmenter(options);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("outputs 3 classes but the class map has 2"), std::string::npos) << e.what();
  }
}

TEST(OnnxSegmenter, MissingInputChannelIsAConfigError) {
  OnnxSegmenter segmenter(gray_options());
  SegmenterInput input;
  input.rgb = cv::Mat(8, 8, CV_8UC3, cv::Scalar(0));
  input.color_size = cv::Size(8, 8);
  EXPECT_THROW(segmenter.segment(input), ConfigError);
}

TEST(OnnxSegmenter, OptionsValidate) {
  EXPECT_NO_THROW(gray_options().validate());
  auto no_model = gray_options();
  no_model.model.clear();
  EXPECT_THROW(no_model.validate(), ConfigError);
  auto bad_size = gray_options();
  bad_size.input_width = 0;
  EXPECT_THROW(bad_size.validate(), ConfigError);
  auto bad_std = gray_options();
  bad_std.std = {0.0};
  EXPECT_THROW(bad_std.validate(), ConfigError);
  auto bad_mean = gray_options();
  bad_mean.mean = {0.0, 0.0};  // ir has one channel
  EXPECT_THROW(bad_mean.validate(), ConfigError);
  auto bad_map = gray_options();
  bad_map.class_map = {0, 300};
  EXPECT_THROW(bad_map.validate(), ConfigError);
  EXPECT_THROW(parse_input_channel("depth"), ConfigError);
  EXPECT_EQ(parse_input_channel("gray"), InputChannel::gray);
}

}  // namespace
}  // namespace orslam
