// Semantic rule (issue 7): features on pixels of a dynamic class ("human") are dynamic outright;
// and the --dynamic modes.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "core/error.h"
#include "dynamic/dynamic_labelling.h"

namespace orslam::dynamic {

bool on_dynamic_class(const cv::Mat& labels, const Eigen::Vector2d& pixel, std::span<const int> dynamic_classes) {
  if (labels.empty()) return false;  // no segmentation for this frame
  if (labels.type() != CV_8UC1) {
    throw DegenerateInputError("on_dynamic_class: label image must be CV_8UC1, got type " +
                               std::to_string(labels.type()));
  }
  if (!pixel.allFinite()) return false;
  // Pixel centres at integer coordinates (OpenCV keypoints): the label of the nearest pixel.
  const long col = std::lround(pixel.x()), row = std::lround(pixel.y());
  if (col < 0 || row < 0 || col >= labels.cols || row >= labels.rows) return false;
  const int label = labels.at<std::uint8_t>(static_cast<int>(row), static_cast<int>(col));
  return std::find(dynamic_classes.begin(), dynamic_classes.end(), label) != dynamic_classes.end();
}

DynamicMode parse_dynamic_mode(const std::string& text) {
  if (text == "none") return DynamicMode::none;
  if (text == "semantic") return DynamicMode::semantic;
  if (text == "crf") return DynamicMode::crf;
  if (text == "crf+semantic") return DynamicMode::crf_semantic;
  throw ConfigError("unknown dynamic mode '" + text + "' (expected none, semantic, crf or crf+semantic)");
}

std::string to_string(DynamicMode mode) {
  switch (mode) {
    case DynamicMode::none: return "none";
    case DynamicMode::semantic: return "semantic";
    case DynamicMode::crf: return "crf";
    case DynamicMode::crf_semantic: return "crf+semantic";
  }
  throw ConfigError("unknown DynamicMode value " + std::to_string(static_cast<int>(mode)));
}

bool uses_crf(DynamicMode mode) { return mode == DynamicMode::crf || mode == DynamicMode::crf_semantic; }
bool uses_semantic(DynamicMode mode) { return mode == DynamicMode::semantic || mode == DynamicMode::crf_semantic; }

}  // namespace orslam::dynamic
