// One call per frame for SLAM: epipolar cue, LC-CRF and semantic rule by --dynamic mode.
#include <cmath>
#include <string>

#include "core/error.h"
#include "dynamic/dynamic_labelling.h"

namespace orslam::dynamic {

FrameLabelling label_frame(DynamicMode mode, std::span<LandmarkCues> cues,
                           std::span<const Eigen::Vector2d> reference_pixels, const cv::Mat& labels,
                           std::span<const int> dynamic_classes, const CrfOptions& crf,
                           const EpipolarOptions& epipolar) {
  if (!reference_pixels.empty() && reference_pixels.size() != cues.size()) {
    throw DegenerateInputError("label_frame: " + std::to_string(reference_pixels.size()) + " reference pixels for " +
                               std::to_string(cues.size()) + " landmarks");
  }
  FrameLabelling out;
  out.is_dynamic.assign(cues.size(), 0);
  if (uses_crf(mode)) {
    // Gamma for the features matched in the reference frame; unknown (< 0) for the others.
    std::vector<Eigen::Vector2d> reference, current;
    std::vector<std::size_t> matched;
    for (std::size_t i = 0; i < reference_pixels.size(); ++i) {
      if (reference_pixels[i].allFinite()) {
        matched.push_back(i);
        reference.push_back(reference_pixels[i]);
        current.push_back(cues[i].pixel);
      }
    }
    const std::vector<double> gamma = epipolar_distances(reference, current, epipolar);
    for (LandmarkCues& c : cues) c.gamma = -1.0;
    for (std::size_t k = 0; k < gamma.size(); ++k) cues[matched[k]].gamma = gamma[k] / cues[matched[k]].scale;
    CrfResult result = label_landmarks(cues, crf);
    for (std::size_t i = 0; i < cues.size(); ++i) {
      if (result.is_dynamic[i]) {
        out.is_dynamic[i] = 1;
        ++out.crf_rejected;
      }
    }
    out.static_probability = std::move(result.static_probability);
  }
  if (uses_semantic(mode)) {
    for (std::size_t i = 0; i < cues.size(); ++i) {
      const bool on_class = labels.empty() ? cues[i].on_dynamic_class_before
                                           : on_dynamic_class(labels, cues[i].pixel, dynamic_classes);
      if (on_class) {
        out.is_dynamic[i] = 1;
        ++out.semantic_rejected;
      }
    }
  }
  return out;
}

}  // namespace orslam::dynamic
