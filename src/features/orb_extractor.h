#pragma once
// ORB features over a scale pyramid with an even spatial distribution (ORB-SLAM's
// ORBextractor: FAST per grid cell with a fallback threshold, quadtree distribution
// per level, intensity-centroid orientation, rBRIEF descriptors with OpenCV's pattern
// so that descriptors match those of cv::ORB, which the vocabulary is trained on).
#include <vector>

#include <opencv2/core.hpp>

namespace orslam::features {

struct OrbOptions {
  // Number of features at 640 x 480 and below; larger images get more, in proportion to
  // their area. Smaller ones keep the full count: a 320 x 240 rig camera with a quarter
  // of it (250) lost tracking on 118 and 178 of 300 frames (dynamic 934, lowlight 932),
  // with 1000 on 0 and 35.
  int features_at_vga = 1000;
  int levels = 8;
  double scale_factor = 1.2;
  int fast_threshold = 20;      // FAST threshold tried first in each cell
  int min_fast_threshold = 7;   // fallback in cells where nothing passes fast_threshold
  int cell_size = 30;           // grid cell (pixels) for the FAST thresholds

  void validate() const;  // throws ConfigError
  // Feature budget for an image of this size.
  int features_for(int width, int height) const;
};

struct OrbFeatures {
  std::vector<cv::KeyPoint> keypoints;  // level-0 pixel coordinates; octave = pyramid level; angle in degrees
  cv::Mat descriptors;                  // N x 32, CV_8U
};

// FAST corners (non-maximum suppressed) with ORB-SLAM's two thresholds per grid cell
// of options.cell_size: those passing fast_threshold, or, in a cell without any, those
// passing min_fast_threshold. Cell (cx, cy) holds the pixels with
// x * cols / width == cx, cols = width / cell_size (likewise for y). gray: CV_8UC1.
std::vector<cv::KeyPoint> detect_cell_corners(const cv::Mat& gray, const OrbOptions& options);

class OrbExtractor {
 public:
  explicit OrbExtractor(const OrbOptions& options = {});

  // gray: CV_8UC1. Deterministic for the same image.
  OrbFeatures extract(const cv::Mat& gray) const;

  const OrbOptions& options() const { return options_; }
  const std::vector<double>& scales() const { return scales_; }           // scale of each level (1.2^l)
  const std::vector<double>& level_sigma2() const { return sigma2_; }     // scale^2 per level
  const std::vector<double>& inv_level_sigma2() const { return inv_sigma2_; }

 private:
  OrbOptions options_;
  std::vector<double> scales_, sigma2_, inv_sigma2_;
  std::vector<int> umax_;  // intensity-centroid circle bounds
};

}  // namespace orslam::features
