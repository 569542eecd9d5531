#pragma once
// Training material for a vocabulary: images from folders, augmented views of
// them (so that a few photographs cover the scales, rotations, blur and lighting
// a moving camera sees) and their ORB descriptors.
#include <cstdint>
#include <filesystem>
#include <vector>

#include <opencv2/core.hpp>

namespace orslam::bow {

// The extractor whose descriptor distribution the vocabulary should match: the
// SLAM's ORB settings (issue 4: ~1000 features, 8 levels, factor 1.2).
struct OrbOptions {
  int features = 1000;
  int levels = 8;
  float scale_factor = 1.2f;

  void validate() const;  // throws ConfigError
};

struct AugmentOptions {
  int views = 0;         // augmented views per image, besides the image itself
  int width = 640;       // size of every view (and of the un-augmented image, fitted and centred)
  int height = 480;
  double min_scale = 0.6;  // zoom relative to fitting the image into the view
  double max_scale = 1.8;
  double max_rotation_deg = 30.0;
  double max_tilt = 0.12;     // corner displacement of the perspective warp, fraction of the view size
  double max_blur_sigma = 1.5;
  double max_noise_sigma = 4.0;
  double min_gain = 0.6;
  double max_gain = 1.4;
  double max_bias = 30.0;

  void validate() const;  // throws ConfigError
};

// Image files (.png .jpg .jpeg .bmp .pgm .ppm) directly in `folder`, sorted by name.
// Throws InputError when the folder is missing or holds no image.
std::vector<std::filesystem::path> list_images(const std::filesystem::path& folder);

// At most max_count paths, evenly spaced over `paths` (all of them when max_count is 0).
std::vector<std::filesystem::path> evenly_spaced(const std::vector<std::filesystem::path>& paths,
                                                 std::size_t max_count);

// views[0] is `gray` fitted into width x height; then options.views random
// homographies (scale, rotation, perspective, translation) with blur, noise and
// gain/bias. Deterministic for a seed. `gray` is CV_8UC1.
std::vector<cv::Mat> augmented_views(const cv::Mat& gray, const AugmentOptions& options, std::uint64_t seed);

// ORB descriptors (N x 32 CV_8U) of a CV_8UC1 image.
cv::Mat orb_descriptors(const cv::Mat& gray, const OrbOptions& options);

}  // namespace orslam::bow
