#include "segmentation/dice.h"

#include "core/error.h"

namespace orslam {

void DiceCounts::add(const DiceCounts& other) {
  intersection += other.intersection;
  predicted += other.predicted;
  truth += other.truth;
}

std::optional<double> DiceCounts::dice() const {
  if (predicted + truth == 0) return std::nullopt;
  return 2.0 * static_cast<double>(intersection) / static_cast<double>(predicted + truth);
}

DiceCounts dice_counts(const cv::Mat& predicted, const cv::Mat& truth, int label) {
  if (predicted.type() != CV_8UC1 || truth.type() != CV_8UC1 || predicted.size() != truth.size()) {
    throw ConfigError("dice: label images must be CV_8UC1 of the same size");
  }
  const cv::Mat a = predicted == label;
  const cv::Mat b = truth == label;
  DiceCounts counts;
  counts.predicted = cv::countNonZero(a);
  counts.truth = cv::countNonZero(b);
  counts.intersection = cv::countNonZero(a & b);
  return counts;
}

}  // namespace orslam
