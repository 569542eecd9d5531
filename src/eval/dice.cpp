#include "eval/dice.h"

#include <algorithm>

#include <fmt/format.h>

#include "core/error.h"
#include "io/images.h"

namespace orslam {

std::optional<double> dice_coefficient(const cv::Mat& predicted, const cv::Mat& ground_truth, int class_id) {
  CV_Assert(predicted.type() == CV_8UC1 && ground_truth.type() == CV_8UC1 && predicted.size() == ground_truth.size());
  std::size_t a = 0, b = 0, both = 0;
  const auto id = static_cast<std::uint8_t>(class_id);
  for (int r = 0; r < predicted.rows; ++r) {
    const std::uint8_t* p = predicted.ptr<std::uint8_t>(r);
    const std::uint8_t* g = ground_truth.ptr<std::uint8_t>(r);
    for (int c = 0; c < predicted.cols; ++c) {
      const bool in_p = p[c] == id, in_g = g[c] == id;
      a += in_p;
      b += in_g;
      both += in_p && in_g;
    }
  }
  if (a + b == 0) return std::nullopt;
  return 2.0 * static_cast<double>(both) / static_cast<double>(a + b);
}

DiceSummary summarize_dice(const std::vector<FrameDice>& per_frame) {
  DiceSummary s;
  s.per_frame = per_frame;
  std::vector<double> values;
  for (const FrameDice& f : per_frame) {
    if (f.dice) values.push_back(*f.dice);
    else ++s.frames_both_empty;
  }
  const ErrorStatistics st = compute_statistics(values);
  s.mean = st.mean;
  s.std = st.std;
  s.median = st.median;
  s.frames = st.count;
  return s;
}

std::vector<std::filesystem::path> label_frames(const std::filesystem::path& dir) {
  if (!std::filesystem::is_directory(dir)) throw InputError(dir, "folder not found");
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() == ".png") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

DiceSummary evaluate_dice_folders(const std::filesystem::path& predicted_dir, const std::filesystem::path& gt_dir,
                                  int class_id) {
  if (!std::filesystem::is_directory(predicted_dir)) throw InputError(predicted_dir, "folder not found");
  if (class_id < 0 || class_id > 255) throw ConfigError(fmt::format("class id {} is not in 0..255", class_id));
  const std::vector<std::filesystem::path> gt_files = label_frames(gt_dir);
  std::vector<FrameDice> per_frame;
  std::size_t missing = 0;
  for (const auto& gt_file : gt_files) {
    const auto predicted_file = predicted_dir / gt_file.filename();
    if (!std::filesystem::exists(predicted_file)) {
      ++missing;
      continue;
    }
    const cv::Mat gt = read_label_image(gt_file);
    const cv::Mat predicted = read_label_image(predicted_file, gt.cols, gt.rows);
    per_frame.push_back({gt_file.filename().string(), dice_coefficient(predicted, gt, class_id)});
  }
  if (per_frame.empty()) {
    throw InputError(predicted_dir, fmt::format("no label PNG matches a file name in {}", gt_dir.string()));
  }
  DiceSummary s = summarize_dice(per_frame);
  s.frames_missing_prediction = missing;
  return s;
}

}  // namespace orslam
