#pragma once
// Pictures of a segmentation against its ground truth, for looking at what DICE
// measures: over the frame's image in grey, the pixels both masks give the class are
// green, those only the prediction gives it red (false positives), those it misses
// blue. Several predictions of one frame (network, SLAM, fused) go side by side.
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace orslam {

// 8-bit grey of any image: colour converted; 16-bit (IR, depth) stretched between its
// 1st and 99th percentiles of non-zero pixels; empty: mid grey of `size`.
cv::Mat display_grey(const cv::Mat& image, cv::Size size);

// CV_8UC3 (BGR): display_grey(image) with the agreement of predicted and ground_truth
// (CV_8UC1 label images of one size) on class_id blended over it.
cv::Mat dice_overlay(const cv::Mat& image, const cv::Mat& predicted, const cv::Mat& ground_truth, int class_id);

struct OverlayPanel {
  cv::Mat overlay;      // from dice_overlay
  std::string caption;  // drawn in a strip above it
};

// The panels left to right, each under its caption (all panels of one size).
cv::Mat side_by_side(const std::vector<OverlayPanel>& panels);

// One ground-truth frame's predictions (the same file name in each folder) side by side,
// captioned with the folder's name and the frame's DICE, over image_dir's image of the
// same name where there is one (empty image_dir: grey).
cv::Mat frame_overlay(const std::vector<std::filesystem::path>& predicted_dirs, const std::filesystem::path& gt_file,
                      const std::filesystem::path& image_dir, int class_id);

// For every ground-truth frame (*.png of gt_dir) that each predicted folder has:
// out_dir/<frame>.png, its frame_overlay. Returns how many frames were written; InputError naming a
// folder that does not exist.
std::size_t write_dice_overlays(const std::vector<std::filesystem::path>& predicted_dirs, const std::filesystem::path& gt_dir,
                                const std::filesystem::path& image_dir, int class_id, const std::filesystem::path& out_dir);

}  // namespace orslam
