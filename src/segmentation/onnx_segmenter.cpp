#include "segmentation/onnx_segmenter.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "core/text_parse.h"
#include "segmentation/onnx_model_check.h"

namespace orslam {
namespace {

int channel_count(InputChannel channel) { return channel == InputChannel::rgb ? 3 : 1; }

// OpenCV's messages run over several lines; an error here is one.
std::string first_line(const std::string& text) { return text.substr(0, text.find('\n')); }

// The image the network reads, as CV_32F with the channel count of the input.
cv::Mat network_image(const SegmenterInput& input, InputChannel channel) {
  cv::Mat image;
  switch (channel) {
    case InputChannel::ir:
      if (input.ir.empty()) throw ConfigError("onnx segmenter: input channel 'ir' but the frame has no IR image");
      if (input.ir.channels() != 1) throw ConfigError("onnx segmenter: IR image must have one channel");
      input.ir.convertTo(image, CV_32F);
      return image;
    case InputChannel::rgb:
      if (input.rgb.empty()) throw ConfigError("onnx segmenter: input channel 'rgb' but the frame has no colour image");
      cv::cvtColor(input.rgb, image, cv::COLOR_BGR2RGB);
      image.convertTo(image, CV_32F);
      return image;
    case InputChannel::gray:
      if (input.rgb.empty()) throw ConfigError("onnx segmenter: input channel 'gray' but the frame has no colour image");
      cv::cvtColor(input.rgb, image, cv::COLOR_BGR2GRAY);
      image.convertTo(image, CV_32F);
      return image;
  }
  throw ConfigError("onnx segmenter: unknown input channel");
}

double per_channel(const std::vector<double>& values, int channel) {
  return values.size() == 1 ? values[0] : values[static_cast<std::size_t>(channel)];
}

}  // namespace

InputChannel parse_input_channel(const std::string& text) {
  if (text == "ir") return InputChannel::ir;
  if (text == "rgb") return InputChannel::rgb;
  if (text == "gray") return InputChannel::gray;
  throw ConfigError(fmt::format("input channel must be ir, rgb or gray, got '{}'", text));
}

std::string to_string(InputChannel channel) {
  switch (channel) {
    case InputChannel::ir: return "ir";
    case InputChannel::rgb: return "rgb";
    case InputChannel::gray: return "gray";
  }
  return "?";
}

InputTransform parse_input_transform(const std::string& text) {
  if (text == "linear") return InputTransform::linear;
  if (text == "log") return InputTransform::log;
  throw ConfigError(fmt::format("input transform must be linear or log, got '{}'", text));
}

std::string to_string(InputTransform transform) { return transform == InputTransform::log ? "log" : "linear"; }

void OnnxSegmenterOptions::validate() const {
  if (model.empty()) throw ConfigError("onnx segmenter: no model path given");
  if (input_width <= 0 || input_height <= 0) {
    throw ConfigError(fmt::format("onnx segmenter: input size must be positive, got {}x{}", input_width, input_height));
  }
  if (!(scale > 0.0)) throw ConfigError(fmt::format("onnx segmenter: scale must be > 0, got {}", scale));
  const std::size_t channels = static_cast<std::size_t>(channel_count(input_channel));
  for (const auto* values : {&mean, &this->std}) {
    if (values->size() != 1 && values->size() != channels) {
      throw ConfigError(fmt::format("onnx segmenter: mean and std need 1 or {} values for input '{}', got {}",
                                    channels, to_string(input_channel), values->size()));
    }
  }
  for (double s : this->std) {
    if (!(s > 0.0)) throw ConfigError(fmt::format("onnx segmenter: std values must be > 0, got {}", s));
  }
  if (class_map.empty()) throw ConfigError("onnx segmenter: class map is empty");
  for (int id : class_map) {
    if (id < 0 || id > 255) throw ConfigError(fmt::format("onnx segmenter: class map id {} is not in 0..255", id));
  }
}

OnnxSegmenter::OnnxSegmenter(OnnxSegmenterOptions options) : options_(std::move(options)) {
  options_.validate();
  if (!std::filesystem::is_regular_file(options_.model)) throw InputError(options_.model, "ONNX model not found");
  // Read once: the bytes checked are the bytes OpenCV loads.
  std::string model_bytes;
  try {
    model_bytes = read_text_file(options_.model);
  } catch (const InputError&) {
    throw InputError(options_.model, "ONNX model is not readable");
  }
  check_onnx_tensors(model_bytes, options_.model);
  // A failure becomes one InputError; OpenCV's own multi-line log of it is muted.
  const auto log_level = cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  try {
    net_ = cv::dnn::readNetFromONNX(model_bytes.data(), model_bytes.size());
    cv::utils::logging::setLogLevel(log_level);
  } catch (const cv::Exception& e) {
    cv::utils::logging::setLogLevel(log_level);
    throw InputError(options_.model, fmt::format("not a loadable ONNX model ({})", first_line(e.err)));
  }
  if (net_.empty()) throw InputError(options_.model, "not a loadable ONNX model");
  net_.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  net_.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);

  const int channels = channel_count(options_.input_channel);
  const int blob_size[] = {1, channels, options_.input_height, options_.input_width};
  const cv::Mat blank(4, blob_size, CV_32F, cv::Scalar(0));
  cv::Mat logits;
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);  // as above, for the probe run
  try {
    logits = forward(blank);
    cv::utils::logging::setLogLevel(log_level);
  } catch (const cv::Exception& e) {
    cv::utils::logging::setLogLevel(log_level);
    throw InputError(options_.model, fmt::format("network does not run on a 1x{}x{}x{} input ({})", channels,
                                                 options_.input_height, options_.input_width, first_line(e.err)));
  }
  if (logits.dims != 4 || logits.size[0] != 1) {
    throw InputError(options_.model, "network output must be logits of layout NCHW with N = 1");
  }
  if (static_cast<std::size_t>(logits.size[1]) != options_.class_map.size()) {
    throw ConfigError(fmt::format("onnx segmenter: {} outputs {} classes but the class map has {} entries ({})",
                                  options_.model.string(), logits.size[1], options_.class_map.size(),
                                  fmt::join(options_.class_map, ", ")));
  }
}

SegmenterNeeds OnnxSegmenter::needs() const {
  SegmenterNeeds needs;
  needs.ir = options_.input_channel == InputChannel::ir;
  needs.rgb = !needs.ir;
  return needs;
}

cv::Mat OnnxSegmenter::make_blob(const SegmenterInput& input) const {
  cv::Mat image = network_image(input, options_.input_channel);
  const cv::Size size(options_.input_width, options_.input_height);
  // INTER_AREA averages when downsampling (512 -> 256 as in the paper), like the
  // training tool's area interpolation.
  if (image.size() != size) cv::resize(image, image, size, 0.0, 0.0, cv::INTER_AREA);
  const int channels = image.channels();
  const int blob_size[] = {1, channels, size.height, size.width};
  cv::Mat blob(4, blob_size, CV_32F);
  std::vector<cv::Mat> planes;
  cv::split(image, planes);
  for (int c = 0; c < channels; ++c) {
    cv::Mat plane(size, CV_32F, blob.ptr<float>(0, c));
    cv::Mat& value = planes[static_cast<std::size_t>(c)];
    const double std_c = per_channel(options_.std, c);
    if (options_.transform == InputTransform::log) {
      value.convertTo(value, CV_32F, options_.scale, 1.0);
      cv::log(value, value);
      value.convertTo(plane, CV_32F, 1.0 / std_c, -per_channel(options_.mean, c) / std_c);
    } else {
      value.convertTo(plane, CV_32F, options_.scale / std_c, -per_channel(options_.mean, c) / std_c);
    }
  }
  return blob;
}

cv::Mat OnnxSegmenter::forward(const cv::Mat& blob) {
  net_.setInput(blob);
  return net_.forward().clone();
}

cv::Mat OnnxSegmenter::labels_from_logits(const cv::Mat& logits) const {
  const int classes = logits.size[1];
  const int rows = logits.size[2];
  const int cols = logits.size[3];
  // A pixel no class scores above -inf on (NaN or -inf logits) is class 0's, the tie rule's.
  cv::Mat labels(rows, cols, CV_8UC1, cv::Scalar(options_.class_map.front()));
  cv::Mat best(rows, cols, CV_32F, cv::Scalar(-std::numeric_limits<float>::infinity()));
  for (int k = 0; k < classes; ++k) {
    const cv::Mat plane(rows, cols, CV_32F, const_cast<float*>(logits.ptr<float>(0, k)));
    const uchar id = static_cast<uchar>(options_.class_map[static_cast<std::size_t>(k)]);
    for (int r = 0; r < rows; ++r) {
      const float* score = plane.ptr<float>(r);
      float* best_row = best.ptr<float>(r);
      uchar* label_row = labels.ptr<uchar>(r);
      for (int c = 0; c < cols; ++c) {
        // Strictly greater: ties go to the lowest output index, like torch.argmax.
        if (score[c] > best_row[c]) {
          best_row[c] = score[c];
          label_row[c] = id;
        }
      }
    }
  }
  return labels;
}

cv::Mat OnnxSegmenter::segment(const SegmenterInput& input) {
  const cv::Mat labels = labels_from_logits(forward(make_blob(input)));
  if (input.color_size.empty() || labels.size() == input.color_size) return labels;
  cv::Mat resized;
  cv::resize(labels, resized, input.color_size, 0.0, 0.0, cv::INTER_NEAREST);
  return resized;
}

}  // namespace orslam
