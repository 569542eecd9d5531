// The shipped default model (models/segmenter.onnx): OpenCV DNN must reproduce
// PyTorch's output on the reference input that tools/train_segmenter.py wrote.
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "io/images.h"
#include "segmentation/segmenter_config.h"

namespace orslam {
namespace {

const std::filesystem::path kData = ORSLAM_SEGMENTATION_TEST_DATA;

TEST(DefaultModel, IsFoundAndSmall) {
  const auto path = default_segmenter_model_path();
  EXPECT_EQ(path.filename(), "segmenter.onnx");
  EXPECT_LE(std::filesystem::file_size(path), 10u * 1024u * 1024u);
}

TEST(DefaultModel, OpenCvMatchesPyTorchOnTheReferenceInput) {
  OnnxSegmenterOptions options;  // the defaults are the default model's preprocessing
  options.model = default_segmenter_model_path();
  OnnxSegmenter segmenter(options);
  SegmenterInput input;
  input.ir = read_ir_image(kData / "segmenter_reference_ir.png", 256, 256);
  input.color_size = cv::Size(256, 256);
  const cv::Mat logits = segmenter.forward(segmenter.make_blob(input));
  ASSERT_EQ(logits.size[1], static_cast<int>(options.class_map.size()));
  ASSERT_EQ(logits.size[2], 256);

  std::ifstream file(kData / "segmenter_reference_logits.txt");
  std::string line;
  int checked = 0;
  while (std::getline(file, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    int row = 0, col = 0;
    fields >> row >> col;
    for (int k = 0; k < logits.size[1]; ++k) {
      double expected = 0.0;
      fields >> expected;
      EXPECT_NEAR(logits.ptr<float>(0, k, row)[col], expected, 1e-3 * (1.0 + std::abs(expected)))
          << "pixel " << row << "," << col << " class " << k;
    }
    ++checked;
  }
  EXPECT_EQ(checked, 64);

  const cv::Mat expected = read_label_image(kData / "segmenter_reference_labels.png", 256, 256);
  const cv::Mat labels = segmenter.segment(input);
  const double agree = 1.0 - cv::countNonZero(labels != expected) / (256.0 * 256.0);
  EXPECT_GT(agree, 0.999);  // argmax may differ only at near-ties
}

}  // namespace
}  // namespace orslam
