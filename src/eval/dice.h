#pragma once
// DICE = 2|A ∩ B| / (|A| + |B|) of one class between a predicted and a ground-truth
// label image, and its summary over folders of label PNGs matched by file name.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "eval/statistics.h"

namespace orslam {

// nullopt when the class is absent from both images. Images must be CV_8UC1 of one size.
std::optional<double> dice_coefficient(const cv::Mat& predicted, const cv::Mat& ground_truth, int class_id);

struct FrameDice {
  std::string frame;  // file name (timestamp)
  std::optional<double> dice;
};

struct DiceSummary {
  double mean = 0.0, std = 0.0, median = 0.0;
  std::size_t frames = 0;             // frames in the statistics
  std::size_t frames_both_empty = 0;  // left out: class in neither mask
  std::size_t frames_missing_prediction = 0;  // ground-truth frames with no predicted file
  std::vector<FrameDice> per_frame;
};

DiceSummary summarize_dice(const std::vector<FrameDice>& per_frame);

// The frames of a folder of label PNGs: its *.png files, sorted; InputError when the
// folder is absent.
std::vector<std::filesystem::path> label_frames(const std::filesystem::path& dir);

// Frames are the *.png files of gt_dir; a frame without a prediction is counted as
// missing (not scored). Throws InputError when a folder is absent or no frame matches.
DiceSummary evaluate_dice_folders(const std::filesystem::path& predicted_dir, const std::filesystem::path& gt_dir,
                                  int class_id);

}  // namespace orslam
