#pragma once
// A segmentation network in ONNX run through OpenCV DNN on the CPU. The paper runs
// DeepLab V3+ on the IR image downsampled to 256x256 and upsamples the result to the
// colour resolution; this segmenter does the same for any network with one input
// (N=1, C, H, W) and one output of per-class logits (1, classes, h, w).
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/dnn.hpp>

#include "segmentation/segmenter.h"

namespace orslam {

enum class InputChannel { ir, rgb, gray };
InputChannel parse_input_channel(const std::string& text);  // ConfigError on anything else
std::string to_string(InputChannel channel);

// log compresses the IR image's 1/r^2 fall-off so near and far surfaces share a range.
enum class InputTransform { linear, log };
InputTransform parse_input_transform(const std::string& text);  // ConfigError on anything else
std::string to_string(InputTransform transform);

// The defaults are the preprocessing and classes of the shipped default model
// (models/segmenter.onnx, trained by tools/train_segmenter.py; see models/segmenter.md).
struct OnnxSegmenterOptions {
  std::filesystem::path model;
  InputChannel input_channel = InputChannel::ir;
  int input_width = 256;
  int input_height = 256;
  // Network input per channel: (f(pixel * scale) - mean[c]) / std[c] with f the
  // identity (linear) or log(1 + x) (log). One value of mean/std applies to every
  // channel. rgb is fed in RGB order, gray/ir as 1 channel.
  InputTransform transform = InputTransform::log;
  double scale = 0.01;
  std::vector<double> mean = {1.3};
  std::vector<double> std = {0.6};
  // class_map[i] = orslam label id of the network's output channel i.
  std::vector<int> class_map = {0, 1, 2, 3, 4, 5, 6, 7};

  void validate() const;  // ConfigError naming the bad field
};

class OnnxSegmenter : public Segmenter {
 public:
  // Loads the network and runs it once on a blank input to check that its output
  // has as many classes as the class map. Throws InputError for a missing or
  // unreadable model, ConfigError for a class-count mismatch or bad options.
  explicit OnnxSegmenter(OnnxSegmenterOptions options);

  cv::Mat segment(const SegmenterInput& input) override;
  SegmenterNeeds needs() const override;
  std::string name() const override { return "onnx"; }

  // The network input blob (1, C, H, W) for an image, and the raw network output
  // (1, classes, h, w): exposed for tests and the benchmark.
  cv::Mat make_blob(const SegmenterInput& input) const;
  cv::Mat forward(const cv::Mat& blob);
  // Argmax over classes mapped through the class map, at the network's output size.
  cv::Mat labels_from_logits(const cv::Mat& logits) const;

  const OnnxSegmenterOptions& options() const { return options_; }

 private:
  OnnxSegmenterOptions options_;
  cv::dnn::Net net_;
};

}  // namespace orslam
