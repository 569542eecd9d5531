#include "eval/dice_overlay.h"

#include <algorithm>

#include <fmt/format.h>

#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "eval/dice.h"
#include "io/images.h"

namespace orslam {
namespace {

constexpr int kCaptionHeight = 28;  // pixels of the strip above each panel
constexpr int kGap = 6;             // pixels between panels

}  // namespace

cv::Mat display_grey(const cv::Mat& image, cv::Size size) {
  if (image.empty()) return cv::Mat(size, CV_8UC1, cv::Scalar(128));
  cv::Mat grey;
  if (image.channels() == 3) {
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  } else if (image.channels() == 4) {
    cv::cvtColor(image, grey, cv::COLOR_BGRA2GRAY);
  } else {
    grey = image;
  }
  if (grey.depth() == CV_8U) return grey.clone();
  // A sensor's 16-bit range is mostly empty: stretch what the scene uses.
  std::vector<float> values;
  cv::Mat as_float;
  grey.convertTo(as_float, CV_32F);
  for (int r = 0; r < as_float.rows; ++r) {
    const float* row = as_float.ptr<float>(r);
    for (int c = 0; c < as_float.cols; ++c) {
      if (row[c] > 0.0f) values.push_back(row[c]);
    }
  }
  if (values.empty()) return cv::Mat(grey.size(), CV_8UC1, cv::Scalar(0));
  const auto at = [&](double fraction) {
    const auto k = static_cast<std::ptrdiff_t>(fraction * static_cast<double>(values.size() - 1));
    std::nth_element(values.begin(), values.begin() + k, values.end());
    return values[static_cast<std::size_t>(k)];
  };
  const float low = at(0.01), high = std::max(at(0.99), low + 1.0f);
  cv::Mat out;
  as_float.convertTo(out, CV_8U, 255.0 / (high - low), -255.0 * low / (high - low));
  return out;
}

cv::Mat dice_overlay(const cv::Mat& image, const cv::Mat& predicted, const cv::Mat& ground_truth, int class_id) {
  CV_Assert(predicted.type() == CV_8UC1 && ground_truth.type() == CV_8UC1 && predicted.size() == ground_truth.size());
  cv::Mat grey = display_grey(image, predicted.size());
  if (grey.size() != predicted.size()) cv::resize(grey, grey, predicted.size(), 0.0, 0.0, cv::INTER_AREA);
  cv::Mat out;
  cv::cvtColor(grey, out, cv::COLOR_GRAY2BGR);
  const cv::Mat in_predicted = predicted == class_id, in_truth = ground_truth == class_id;
  const cv::Scalar green(0, 200, 0), red(0, 0, 230), blue(230, 80, 0);  // BGR
  const std::pair<cv::Mat, cv::Scalar> layers[] = {{in_predicted & in_truth, green},
                                                   {in_predicted & ~in_truth, red},
                                                   {~in_predicted & in_truth, blue}};
  for (const auto& [where, colour] : layers) {
    cv::Mat tinted;
    cv::addWeighted(out, 0.5, cv::Mat(out.size(), CV_8UC3, colour), 0.5, 0.0, tinted);
    tinted.copyTo(out, where);
  }
  return out;
}

cv::Mat side_by_side(const std::vector<OverlayPanel>& panels) {
  std::vector<cv::Mat> columns;
  for (const OverlayPanel& panel : panels) {
    if (!columns.empty()) columns.emplace_back(panel.overlay.rows + kCaptionHeight, kGap, CV_8UC3, cv::Scalar(255, 255, 255));
    cv::Mat column(panel.overlay.rows + kCaptionHeight, panel.overlay.cols, CV_8UC3, cv::Scalar(255, 255, 255));
    panel.overlay.copyTo(column(cv::Rect(0, kCaptionHeight, panel.overlay.cols, panel.overlay.rows)));
    cv::putText(column, panel.caption, cv::Point(6, kCaptionHeight - 8), cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 1,
                cv::LINE_AA);
    columns.push_back(column);
  }
  cv::Mat out;
  cv::hconcat(columns, out);
  return out;
}

cv::Mat frame_overlay(const std::vector<std::filesystem::path>& predicted_dirs, const std::filesystem::path& gt_file,
                      const std::filesystem::path& image_dir, int class_id) {
  const auto frame = gt_file.filename();
  const cv::Mat truth = read_label_image(gt_file);
  const cv::Mat image = !image_dir.empty() && std::filesystem::exists(image_dir / frame) ? read_image(image_dir / frame) : cv::Mat();
  std::vector<OverlayPanel> panels;
  for (const auto& dir : predicted_dirs) {
    const cv::Mat predicted = read_label_image(dir / frame, truth.cols, truth.rows);
    const std::optional<double> dice = dice_coefficient(predicted, truth, class_id);
    const auto normal = dir.lexically_normal();
    const std::string name = (normal.has_filename() ? normal.filename() : normal.parent_path().filename()).string();
    panels.push_back({dice_overlay(image, predicted, truth, class_id),
                      dice ? fmt::format("{}  DICE {:.3f}", name, *dice) : fmt::format("{}  (class in neither)", name)});
  }
  return side_by_side(panels);
}

std::size_t write_dice_overlays(const std::vector<std::filesystem::path>& predicted_dirs, const std::filesystem::path& gt_dir,
                                const std::filesystem::path& image_dir, int class_id, const std::filesystem::path& out_dir) {
  for (const auto& dir : predicted_dirs) {
    if (!std::filesystem::is_directory(dir)) throw InputError(dir, "folder not found");
  }
  if (!image_dir.empty() && !std::filesystem::is_directory(image_dir)) throw InputError(image_dir, "image folder not found");
  const std::vector<std::filesystem::path> gt_files = label_frames(gt_dir);
  std::size_t written = 0;
  for (const auto& gt_file : gt_files) {
    const auto frame = gt_file.filename();
    if (!std::all_of(predicted_dirs.begin(), predicted_dirs.end(), [&](const auto& dir) { return std::filesystem::exists(dir / frame); })) {
      continue;
    }
    write_png(out_dir / frame, frame_overlay(predicted_dirs, gt_file, image_dir, class_id));
    ++written;
  }
  return written;
}

}  // namespace orslam
