#pragma once
// Dynamic landmark rejection (DESIGN.md "Dynamic landmarks"; issue 7):
// the LC-CRF of Du et al. ("Accurate dynamic SLAM using CRF-based long-term
// consistency", TVCG 2022) over the landmarks matched in the current frame, and
// the semantic rule that features on "human" pixels are dynamic.
// Plain data in, labels out: SLAM computes the cues and calls these functions.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace orslam::dynamic {

// Cues of one landmark matched in the current frame.
// Pixel cues are in level-0 pixels of the keypoint's pyramid level (error / scale of the level):
// a keypoint detected at level l is localized to about scale_l pixels (ORB-SLAM's sigma_l), so
// Du et al.'s pixel statistics (mu_alpha, mu_gamma) only describe keypoints in those units.
struct LandmarkCues {
  double alpha = 0.0;     // mean reprojection error over the observing keyframes, each / its level's scale
  int beta = 0;           // number of keyframe observations of the landmark
  // Keyframes since the landmark was created, its own first one included (0 = unknown): a landmark
  // cannot have more observations than that, so its expected beta is min(mu_beta, beta_possible).
  int beta_possible = 0;
  double gamma = -1.0;    // symmetric epipolar distance against the reference frame / scale; < 0 = unknown
  double scale = 1.0;     // pyramid scale of the current keypoint (label_frame divides gamma by it)
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();  // keypoint position in the current image
  // Semantic rule on frames without labels (segmentation runs on every N-th frame only): the
  // landmark was on a dynamic class in the last labelled frame that saw it.
  bool on_dynamic_class_before = false;
};

struct CrfOptions {
  // Unary: Gaussian likelihoods of the cues (Du et al.'s defaults).
  double mu_alpha = 1.7, sigma_alpha = 0.6;
  double mu_beta = 5.4, sigma_beta = 1.5;
  // mu_beta no higher than the median beta of the frame's landmarks: a young map (few keyframes)
  // cannot have long tracks, and without this every landmark of it would look dynamic.
  bool beta_from_map_age = true;
  double mu_gamma = 0.3, sigma_gamma = 0.2;
  double static_threshold = 0.8;  // a landmark is static when its static probability exceeds this
  double confidence = 0.7;        // confidence of the unary evidence
  // Pairwise Potts kernels: on (alpha, beta) and on image position.
  double weight_cue_kernel = 10.0;
  double weight_position_kernel = 30.0;
  double sigma_position_px = 18.0;
  double sigma_alpha_kernel = 0.6;
  double sigma_beta_kernel = 1.5;
  // The (alpha, beta) kernel sees alpha and beta clamped to mean + this many unary sigmas
  // (beyond, a cue is fully dynamic in the unary and more of it says nothing new).
  double cue_kernel_saturation = 6.0;
  int iterations = 5;  // mean-field iterations

  void validate() const;  // throws ConfigError
};

struct CrfResult {
  std::vector<double> static_probability;  // per landmark, after inference
  std::vector<std::uint8_t> is_dynamic;    // 1 = dynamic
};

// Mean-field inference over the given landmarks (formulation in lc_crf.cpp).
// Throws DegenerateInputError on a cue that is not finite or negative alpha/beta.
CrfResult label_landmarks(std::span<const LandmarkCues> cues, const CrfOptions& options = {});

// Robust estimation of the fundamental matrix for the epipolar cue (ransac: OpenCV's USAC,
// MAGSAC++).
struct EpipolarOptions {
  enum class Method { ransac, lmeds };
  Method method = Method::ransac;
  double ransac_threshold_px = 1.0;  // inlier distance to the epipolar line (RANSAC only)
  double confidence = 0.99;          // probability that the estimate is outlier-free
  int max_iterations = 500;          // RANSAC/LMedS iterations at most

  void validate() const;  // throws ConfigError
};

// Epipolar cue gamma: fundamental matrix between the reference and current pixels of
// the same features (robust estimation), then each pair's symmetric epipolar distance
// in pixels. Returns an empty vector when fewer than 8 pairs are given or F fails.
// The symmetric distance is the mean of the two point-to-epipolar-line distances,
// (d(x_cur, F x_ref) + d(x_ref, F^T x_cur)) / 2, so it reads like one distance in px.
// Throws DegenerateInputError when the two spans differ in length.
std::vector<double> epipolar_distances(std::span<const Eigen::Vector2d> reference,
                                       std::span<const Eigen::Vector2d> current,
                                       const EpipolarOptions& options = {});

// Semantic rule: true when labels (CV_8UC1) at pixel holds one of dynamic_classes.
bool on_dynamic_class(const cv::Mat& labels, const Eigen::Vector2d& pixel, std::span<const int> dynamic_classes);

enum class DynamicMode { none, semantic, crf, crf_semantic };
// "none", "semantic", "crf", "crf+semantic"; throws ConfigError otherwise.
DynamicMode parse_dynamic_mode(const std::string& text);
std::string to_string(DynamicMode mode);
bool uses_crf(DynamicMode mode);       // crf, crf+semantic
bool uses_semantic(DynamicMode mode);  // semantic, crf+semantic

// Everything for one frame, by mode: the epipolar cue for the features that have a reference
// pixel (non-finite = not matched there; fewer than 8 matched = gamma unknown for all), the LC-CRF
// (crf modes), the semantic rule (semantic modes; labels empty = no segmentation for this frame:
// then cues[i].on_dynamic_class_before decides).
// cues[i].gamma is overwritten. reference_pixels is empty or has one entry per cue.
struct FrameLabelling {
  std::vector<std::uint8_t> is_dynamic;  // per landmark: 1 = leave out of pose, mapping and BA
  std::vector<double> static_probability;  // CRF output (crf modes), else empty
  int crf_rejected = 0;       // dynamic by the CRF
  int semantic_rejected = 0;  // dynamic by the semantic rule (counted whether or not the CRF agrees)
};
FrameLabelling label_frame(DynamicMode mode, std::span<LandmarkCues> cues,
                           std::span<const Eigen::Vector2d> reference_pixels, const cv::Mat& labels,
                           std::span<const int> dynamic_classes, const CrfOptions& crf = {},
                           const EpipolarOptions& epipolar = {});

}  // namespace orslam::dynamic
