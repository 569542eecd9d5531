#include "recon/label_evidence.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include "core/error.h"

namespace orslam::recon {

void LabelEvidenceOptions::validate() const {
  if (!(depth_tolerance > 0.0) || !(depth_tolerance_quadratic >= 0.0)) {
    throw ConfigError(fmt::format("label evidence depth tolerance {} + {} z^2 must be positive", depth_tolerance,
                                  depth_tolerance_quadratic));
  }
  if (!(min_view_cos >= 0.0 && min_view_cos < 1.0)) {
    throw ConfigError(fmt::format("label evidence min_view_cos = {} must lie in [0, 1)", min_view_cos));
  }
  if (mask_margin < 0) throw ConfigError(fmt::format("label evidence mask_margin = {} must be non-negative", mask_margin));
}

std::vector<std::uint8_t> uncontradicted(std::span<const LabelVotes> votes) {
  std::vector<std::uint8_t> keep(votes.size());
  for (std::size_t i = 0; i < votes.size(); ++i) keep[i] = votes[i].contradicted() ? 0 : 1;
  return keep;
}

void add_label_votes(const Points& points_world, const Normals& normals_world, const PinholeCamera& camera,
                     const Pose& cam_from_world, const cv::Mat& depth, double depth_scale, const cv::Mat& mask,
                     const LabelEvidenceOptions& options, std::span<LabelVotes> votes) {
  if (votes.size() != points_world.size() || (!normals_world.empty() && normals_world.size() != points_world.size())) {
    throw DegenerateInputError(fmt::format("{} votes and {} normals for {} points", votes.size(), normals_world.size(),
                                           points_world.size()));
  }
  const cv::Size size(camera.width, camera.height);
  if (depth.size() != size || mask.size() != size || mask.type() != CV_8UC1 ||
      (depth.type() != CV_16UC1 && depth.type() != CV_32FC1)) {
    throw DegenerateInputError(fmt::format("label evidence: depth {}x{} and mask {}x{} must be {}x{}", depth.cols,
                                           depth.rows, mask.cols, mask.rows, camera.width, camera.height));
  }
  cv::Mat metres;
  if (depth.type() == CV_16UC1) {
    depth.convertTo(metres, CV_32FC1, 1.0 / depth_scale);
  } else {
    metres = depth;
  }
  // Near the mask's border and at depth edges one pixel decides little: a vote
  // against needs the whole neighbourhood off the mask, and "seen through" needs
  // even the nearest reading around the pixel behind the voxel.
  // Both are new images: the caller's mask and depth stay as they are (the fusion
  // stage votes with the same keyframe views again and again).
  cv::Mat near_mask, nearest;
  if (options.mask_margin > 0) {
    const int k = 2 * options.mask_margin + 1;
    const cv::Mat square = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(k, k));
    cv::dilate(mask, near_mask, square);
    cv::Mat readings = metres.clone();
    readings.setTo(std::numeric_limits<float>::infinity(), metres <= 0.0f);
    cv::erode(readings, nearest, square);
  } else {
    near_mask = mask;
    nearest = metres;
  }
  const Eigen::Matrix3d rotation = cam_from_world.rotation();
  const Eigen::Vector3d translation = cam_from_world.translation();
  for (std::size_t i = 0; i < points_world.size(); ++i) {
    const Eigen::Vector3d p = rotation * points_world[i].cast<double>() + translation;
    if (p.z() <= 0.05) continue;
    if (!normals_world.empty()) {
      const Eigen::Vector3d normal = rotation * normals_world[i].cast<double>();
      if (std::abs(normal.dot(p)) < options.min_view_cos * p.norm()) continue;  // grazing view
    }
    const Eigen::Vector2d pixel = camera.project(p);
    const int u = static_cast<int>(std::lround(pixel.x())), v = static_cast<int>(std::lround(pixel.y()));
    if (u < 0 || v < 0 || u >= camera.width || v >= camera.height) continue;
    const float measured = metres.at<float>(v, u);
    if (!(measured > 0.0f)) continue;
    const double tolerance = options.depth_tolerance + options.depth_tolerance_quadratic * p.z() * p.z();
    LabelVotes& vote = votes[i];
    const auto add = [](std::uint16_t& count) { count = static_cast<std::uint16_t>(std::min<int>(count + 1, 0xFFFF)); };
    if (std::abs(measured - p.z()) <= tolerance) {
      if (mask.at<std::uint8_t>(v, u) != 0) {
        add(vote.table);
      } else if (near_mask.at<std::uint8_t>(v, u) == 0) {
        add(vote.other);
      }
    } else if (nearest.at<float>(v, u) > p.z() + tolerance && std::isfinite(nearest.at<float>(v, u))) {
      add(vote.other);
    }
  }
}

}  // namespace orslam::recon
