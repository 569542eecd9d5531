#include "recon/label_evidence.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include <fmt/format.h>

#include "core/error.h"
#include "recon/depth_points.h"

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
                     const LabelEvidenceOptions& options, std::span<LabelVotes> votes,
                     const std::vector<std::uint8_t>* only) {
  if (votes.size() != points_world.size() || (!normals_world.empty() && normals_world.size() != points_world.size()) ||
      (only && only->size() != points_world.size())) {
    throw DegenerateInputError(fmt::format("{} votes, {} normals and {} flags for {} points", votes.size(),
                                           normals_world.size(), only ? only->size() : points_world.size(),
                                           points_world.size()));
  }
  const cv::Size size(camera.width, camera.height);
  if (depth.size() != size || mask.size() != size || mask.type() != CV_8UC1 ||
      (depth.type() != CV_16UC1 && depth.type() != CV_32FC1)) {
    throw DegenerateInputError(fmt::format("label evidence: depth {}x{} and mask {}x{} must be {}x{}", depth.cols,
                                           depth.rows, mask.cols, mask.rows, camera.width, camera.height));
  }
  // Read in place: a converted copy of the image took 0.06 ms, but 2-3 ms in a third of
  // the keyframes (page faults of a fresh 1.2 MB buffer), more than the votes themselves.
  const DepthInMetres metres_at(depth, depth_scale);
  // Near the mask's border and at depth edges one pixel decides little: a vote
  // against needs the whole neighbourhood off the mask, and "seen through" needs
  // even the nearest reading around the pixel behind the voxel. Only the few voxels
  // those tests reach look at the neighbourhood (clipped at the image border), and
  // the caller's mask and depth stay as they are.
  const int margin = options.mask_margin;
  const auto rows = [&](int v) { return std::pair{std::max(0, v - margin), std::min(camera.height - 1, v + margin)}; };
  const auto columns = [&](int u) { return std::pair{std::max(0, u - margin), std::min(camera.width - 1, u + margin)}; };
  const auto mask_nearby = [&](int u, int v) {
    const auto [top, bottom] = rows(v);
    const auto [left, right] = columns(u);
    for (int y = top; y <= bottom; ++y) {
      const auto* row = mask.ptr<std::uint8_t>(y);
      for (int x = left; x <= right; ++x) {
        if (row[x] != 0) return true;
      }
    }
    return false;
  };
  const auto nearest_reading = [&](int u, int v) {
    float nearest = std::numeric_limits<float>::infinity();
    const auto [top, bottom] = rows(v);
    const auto [left, right] = columns(u);
    for (int y = top; y <= bottom; ++y) {
      for (int x = left; x <= right; ++x) {
        const float reading = metres_at(x, y);
        if (reading > 0.0f) nearest = std::min(nearest, reading);
      }
    }
    return nearest;
  };
  const Eigen::Matrix3d rotation = cam_from_world.rotation();
  const Eigen::Vector3d translation = cam_from_world.translation();
  for (std::size_t i = 0; i < points_world.size(); ++i) {
    if (only && !(*only)[i]) continue;
    const Eigen::Vector3d p = rotation * points_world[i].cast<double>() + translation;
    if (p.z() <= 0.05) continue;
    float weight = 1.0f;
    if (!normals_world.empty()) {
      const Eigen::Vector3d normal = rotation * normals_world[i].cast<double>();
      const double view_cos = std::abs(normal.dot(p)) / p.norm();
      if (view_cos < options.min_view_cos) continue;  // grazing view
      if (options.weight_by_view_angle) weight = static_cast<float>(view_cos);
    }
    const Eigen::Vector2d pixel = camera.project(p);
    const int u = static_cast<int>(std::lround(pixel.x())), v = static_cast<int>(std::lround(pixel.y()));
    if (u < 0 || v < 0 || u >= camera.width || v >= camera.height) continue;
    const float measured = metres_at(u, v);
    if (!(measured > 0.0f)) continue;
    const double tolerance = options.depth_tolerance + options.depth_tolerance_quadratic * p.z() * p.z();
    LabelVotes& vote = votes[i];
    const auto add = [weight](float& count) { count += weight; };
    if (std::abs(measured - p.z()) <= tolerance) {
      if (mask.at<std::uint8_t>(v, u) != 0) {
        add(vote.table);
      } else if (!mask_nearby(u, v)) {
        add(vote.other);
      }
    } else if (measured > p.z() + tolerance) {
      const float nearest = nearest_reading(u, v);
      if (nearest > p.z() + tolerance && std::isfinite(nearest)) add(vote.other);
    }
  }
}

}  // namespace orslam::recon
