#pragma once
// DICE = 2|A ∩ B| / (|A| + |B|) of one class in two label images (DESIGN.md
// "Evaluation"). Kept here until src/eval's DICE is merged; the lead unifies them.
#include <optional>

#include <opencv2/core.hpp>

namespace orslam {

struct DiceCounts {
  long long intersection = 0;  // |A ∩ B|
  long long predicted = 0;     // |A|
  long long truth = 0;         // |B|
  void add(const DiceCounts& other);
  // nullopt when the class is absent from both (DICE undefined).
  std::optional<double> dice() const;
};

// Counts for class `label` of same-size CV_8UC1 images; ConfigError on a size or type mismatch.
DiceCounts dice_counts(const cv::Mat& predicted, const cv::Mat& truth, int label);

}  // namespace orslam
