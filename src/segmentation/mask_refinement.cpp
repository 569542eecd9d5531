#include "segmentation/mask_refinement.h"

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include "core/error.h"

namespace orslam {

void MaskRefinementOptions::validate() const {
  // Above a few hundred pixels the disc is wider than any image (100000 asked OpenCV for 40 GB).
  if (disc_radius_px < 0 || disc_radius_px > 1000) {
    throw ConfigError(fmt::format("refinement disc radius must lie in [0, 1000] px, got {}", disc_radius_px));
  }
}

cv::Mat refine_mask(const cv::Mat& labels, const MaskRefinementOptions& options) {
  options.validate();
  if (labels.type() != CV_8UC1) throw ConfigError("refine_mask: labels must be CV_8UC1");
  if (options.disc_radius_px == 0) return labels.clone();
  const int size = 2 * options.disc_radius_px + 1;
  const cv::Mat disc = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(size, size));
  bool present[256] = {};
  for (int row = 0; row < labels.rows; ++row) {
    const uchar* line = labels.ptr<uchar>(row);
    for (int col = 0; col < labels.cols; ++col) present[line[col]] = true;
  }
  cv::Mat refined = cv::Mat::zeros(labels.size(), CV_8UC1);
  cv::Mat class_mask;
  cv::Mat opened;
  for (int label = 1; label < 256; ++label) {
    if (!present[label]) continue;
    cv::compare(labels, label, class_mask, cv::CMP_EQ);
    // OpenCV's default border lets the class continue past the image edge, so an
    // object cut by the frame (the table usually is) keeps its pixels at the edge.
    cv::morphologyEx(class_mask, opened, cv::MORPH_OPEN, disc);
    refined.setTo(label, opened);
  }
  return refined;
}

}  // namespace orslam
