#include "segmentation/label_segmenters.h"

#include <charconv>
#include <cmath>
#include <optional>

#include <fmt/format.h>

#include "core/error.h"
#include "io/frame_list.h"
#include "io/images.h"

namespace orslam {
namespace {

std::optional<double> timestamp_of(const std::filesystem::path& file) {
  if (file.extension() != ".png") return std::nullopt;
  const std::string stem = file.stem().string();
  double value = 0.0;
  const auto [end, error] = std::from_chars(stem.data(), stem.data() + stem.size(), value);
  if (error != std::errc() || end != stem.data() + stem.size()) return std::nullopt;
  return value;
}

}  // namespace

LabelFileSegmenter::LabelFileSegmenter(std::filesystem::path dir, double max_difference)
    : dir_(std::move(dir)), max_difference_(max_difference) {
  if (!std::filesystem::is_directory(dir_)) throw InputError(dir_, "label folder not found");
  for (const auto& entry : std::filesystem::directory_iterator(dir_)) {
    if (const auto t = timestamp_of(entry.path()); t && entry.is_regular_file()) files_[*t] = entry.path();
  }
  if (files_.empty()) throw InputError(dir_, "label folder holds no <timestamp>.png files");
}

cv::Mat LabelFileSegmenter::segment(const SegmenterInput& input) {
  std::filesystem::path path = dir_ / timestamp_file_name(input.timestamp);
  if (!std::filesystem::exists(path)) {
    const auto after = files_.lower_bound(input.timestamp);
    auto best = files_.end();
    if (after != files_.end()) best = after;
    if (after != files_.begin()) {
      const auto before = std::prev(after);
      if (best == files_.end() || input.timestamp - before->first < best->first - input.timestamp) best = before;
    }
    if (best == files_.end() || std::abs(best->first - input.timestamp) > max_difference_) {
      throw InputError(dir_, fmt::format("no label image for timestamp {:.6f} (within {} s)", input.timestamp,
                                         max_difference_));
    }
    path = best->second;
  }
  return read_label_image(path, input.color_size.width, input.color_size.height);
}

cv::Mat GroundTruthSegmenter::segment(const SegmenterInput& input) {
  if (input.labels.empty()) {
    throw ConfigError(fmt::format("ground-truth segmenter: frame {:.6f} has no ground-truth labels", input.timestamp));
  }
  return input.labels;
}

SegmenterNeeds GroundTruthSegmenter::needs() const {
  SegmenterNeeds needs;
  needs.labels = true;
  return needs;
}

}  // namespace orslam
