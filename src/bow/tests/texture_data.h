#pragma once
// Test material: ORB descriptors of the shared texture photographs and of
// augmented views of them, computed once per test binary.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "bow/training_images.h"
#include "bow/vocabulary.h"
#include "io/images.h"

namespace orslam::bow::testing {

inline std::filesystem::path texture_folder() { return std::filesystem::path(ORSLAM_SHARED_DATA) / "textures"; }

inline const std::vector<cv::Mat>& texture_images() {
  static const std::vector<cv::Mat> images = [] {
    std::vector<cv::Mat> out;
    for (const auto& path : list_images(texture_folder())) out.push_back(read_gray_image(path));
    return out;
  }();
  return images;
}

// Descriptors of `views` augmented views (plus the fitted image) of each texture whose index is in `which`.
inline std::vector<cv::Mat> training_descriptors(const std::vector<std::size_t>& which, int views,
                                                 std::uint64_t seed) {
  AugmentOptions augment;
  augment.views = views;
  OrbOptions orb;
  orb.features = 500;
  std::vector<cv::Mat> out;
  for (const std::size_t i : which) {
    for (const cv::Mat& view : augmented_views(texture_images().at(i), augment, seed + i)) {
      out.push_back(orb_descriptors(view, orb));
    }
  }
  return out;
}

inline std::vector<std::size_t> all_textures() {
  std::vector<std::size_t> which(texture_images().size());
  for (std::size_t i = 0; i < which.size(); ++i) which[i] = i;
  return which;
}

// A small vocabulary (k 8, L 3) over every texture, trained once.
inline const Vocabulary& tiny_vocabulary() {
  static const Vocabulary vocabulary = [] {
    TrainOptions options;
    options.k = 8;
    options.levels = 3;
    return Vocabulary::train(training_descriptors(all_textures(), 3, 100), options);
  }();
  return vocabulary;
}

}  // namespace orslam::bow::testing
