#pragma once
// Mask refinement by morphological opening, per class (paper, Algorithm 1 line 2).
#include <opencv2/core.hpp>

namespace orslam {

struct MaskRefinementOptions {
  int disc_radius_px = 10;  // structuring element: a disc of this radius (0 = no refinement)
  void validate() const;    // ConfigError when negative
};

// Opens each non-background class's mask with a disc. A pixel that the opening
// removes from its class becomes background (0): the opening only removes thin
// structures and specks, it never invents a label for them. Classes stay disjoint
// because each opened mask is a subset of its class's mask.
cv::Mat refine_mask(const cv::Mat& labels, const MaskRefinementOptions& options = {});

}  // namespace orslam
