#pragma once
// Frames: ORB features of one RGB-D image with undistorted positions, depth and the
// virtual right coordinate u_r = u - bf / z (ORB-SLAM2's RGB-D "stereo" keypoints),
// plus a grid for area queries. Keyframes keep the same FrameFeatures.
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "bow/bow_vector.h"
#include "features/orb_extractor.h"
#include "geometry/camera.h"
#include "geometry/se3.h"

namespace orslam::slam {

using KeyframeId = std::uint64_t;
using LandmarkId = std::uint64_t;
inline constexpr std::uint64_t kNoId = 0;  // ids start at 1

// Everything about the sensor and the pyramid that frames share.
struct FrameGeometry {
  PinholeCamera camera;
  double bf = 40.0;            // virtual baseline x fx (px m), ORB-SLAM2's TUM setting
  double close_depth = 3.0;    // metres: a point with depth below this is "close" (reliable)
  double depth_scale = 1000.0;
  std::vector<double> scales, sigma2, inv_sigma2;
  double log_scale_factor = 0.0;
  int levels = 8;
  // Undistorted image bounds and the grid over them.
  double min_x = 0, max_x = 0, min_y = 0, max_y = 0;
  static constexpr int kGridCols = 64, kGridRows = 48;
  double grid_inv_w = 0, grid_inv_h = 0;

  static FrameGeometry make(const PinholeCamera& camera, double depth_scale, double bf, double close_depth,
                            const features::OrbExtractor& extractor);
  bool in_bounds(const Eigen::Vector2d& p) const { return p.x() >= min_x && p.x() < max_x && p.y() >= min_y && p.y() < max_y; }
  // Predicted pyramid level of a landmark seen at `distance` whose max distance is `max_distance`.
  int predict_level(double distance, double max_distance) const;
};

struct FrameFeatures {
  std::vector<cv::KeyPoint> keypoints;   // as detected (distorted pixels)
  std::vector<Eigen::Vector2d> points;   // undistorted pixels
  std::vector<float> depth;              // metres, <= 0: none
  std::vector<float> u_right;            // < 0: none
  cv::Mat descriptors;                   // N x 32
  std::vector<std::vector<int>> grid;    // kGridCols * kGridRows cells of feature indices

  std::size_t size() const { return keypoints.size(); }
  int level(std::size_t i) const { return keypoints[i].octave; }
  // Indices of features within radius r of (x, y) with level in [min_level, max_level] (-1: any).
  std::vector<int> in_area(const FrameGeometry& g, double x, double y, double r, int min_level = -1,
                           int max_level = -1) const;
  // Point in the camera frame of feature i (requires depth).
  Eigen::Vector3d back_project(const FrameGeometry& g, std::size_t i) const;
};

// Puts every feature into the grid cell of its undistorted point (features outside the
// bounds are in no cell); make_frame_features calls it, tests that build features by hand too.
void assign_to_grid(FrameFeatures& features, const FrameGeometry& g);

// Builds the features of an image: extraction, undistortion, depth lookup (depth CV_16UC1
// in depth_scale units, or empty), u_right, grid.
FrameFeatures make_frame_features(const cv::Mat& gray, const cv::Mat& depth, const FrameGeometry& g,
                                  const features::OrbExtractor& extractor);

struct Frame {
  std::uint64_t index = 0;  // position in the input sequence
  double timestamp = 0.0;
  FrameFeatures features;
  std::vector<LandmarkId> landmarks;  // per feature, kNoId when unmatched
  std::vector<char> outlier;          // per feature, set by pose optimization
  std::vector<char> dynamic;          // per feature, set by dynamic rejection
  std::vector<char> on_person;        // per feature, on a person's pixels (semantic labels; without
                                      // labels, a landmark remembered on a person)
  Pose cam_from_world = Pose::Identity();
  cv::Mat labels;  // optional CV_8UC1 semantic labels
  bool make_keyframe = false;  // FrameInput::make_keyframe
  cv::Mat depth;  // CV_16UC1 at tracking size, kept for a frame asked to become a keyframe only
  // The bag-of-words vector and the direct index (vocabulary node -> feature indices),
  // filled once by the tracker when it has a vocabulary and matches the frame against a
  // keyframe or relocalizes it; a keyframe made of the frame takes both. Empty otherwise.
  bow::BowVector bow;
  bow::FeatureVector bow_features;

  void reset_matches();
  int tracked_count() const;  // matched, inlier, static features
};

}  // namespace orslam::slam
