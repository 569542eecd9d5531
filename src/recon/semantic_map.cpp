#include "recon/semantic_map.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "core/error.h"
#include "recon/knn_grid.h"
#include "recon/normals.h"

namespace orslam::recon {
namespace {
using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}
}  // namespace

void SemanticMapOptions::validate() const {
  back_projection.validate();
  voxel_grid.validate();
  outlier_removal.validate();
  icp.validate();
  if (normal_k < 2 || normal_k > outlier_removal.k) {
    throw ConfigError(fmt::format("normal_k = {} must lie in [2, outlier_removal.k = {}]", normal_k, outlier_removal.k));
  }
  if (icp_source_normal_k < 2) throw ConfigError(fmt::format("icp_source_normal_k = {} must be at least 2", icp_source_normal_k));
  if (icp_max_source_points < 1) throw ConfigError("icp_max_source_points must be at least 1");
  if (!(icp_min_inlier_fraction >= 0.0 && icp_min_inlier_fraction <= 1.0)) {
    throw ConfigError(fmt::format("icp_min_inlier_fraction = {} must lie in [0, 1]", icp_min_inlier_fraction));
  }
  if (!(icp_max_correction_translation > 0.0) || !(icp_max_correction_rotation > 0.0)) {
    throw ConfigError("icp_max_correction_translation and _rotation must be positive");
  }
}

SemanticMap::SemanticMap(const PinholeCamera& camera, double depth_scale, const SemanticMapOptions& options)
    : options_(options), projector_(camera, depth_scale), map_(options.voxel_grid) {
  options_.validate();
}

void SemanticMap::clear() {
  map_.clear();
  points_.clear();
  normals_.clear();
  tree_.reset();
}

KeyframeUpdate SemanticMap::integrate(const cv::Mat& depth, const cv::Mat& mask, const Pose& world_from_cam) {
  const auto start = Clock::now();
  KeyframeUpdate update;
  const Points points_cam = projector_.back_project(depth, mask, options_.back_projection);
  update.frame_points = points_cam.size();
  // Pre-voxelization in the camera frame: one weighted point per voxel enters the map.
  VoxelAccumulator frame(options_.voxel_grid);
  frame.add(points_cam);
  update.back_project_ms = ms_since(start);
  return integrate_voxels(frame, world_from_cam, update);
}

KeyframeUpdate SemanticMap::integrate_points(const Points& points_world, const Pose& world_from_cam) {
  const auto start = Clock::now();
  KeyframeUpdate update;
  update.frame_points = points_world.size();
  VoxelAccumulator frame(options_.voxel_grid);
  frame.add(transform_points(world_from_cam.inverse(), points_world));
  update.back_project_ms = ms_since(start);
  return integrate_voxels(frame, world_from_cam, update);
}

KeyframeUpdate SemanticMap::integrate_voxels(const VoxelAccumulator& frame, const Pose& world_from_cam,
                                             KeyframeUpdate update) {
  const auto start = Clock::now();
  update.frame_voxels = frame.size();
  update.world_from_cam_refined = world_from_cam;
  Points frame_world = transform_points(world_from_cam, frame.centroids());

  // ICP onto the camera's existing cloud corrects the SLAM pose's drift.
  const auto icp_start = Clock::now();
  if (options_.use_icp && points_.size() >= options_.icp_min_map_points && !frame_world.empty()) {
    const std::size_t stride = (frame_world.size() + options_.icp_max_source_points - 1) / options_.icp_max_source_points;
    Points source;
    source.reserve(frame_world.size() / stride + 1);
    for (std::size_t i = 0; i < frame_world.size(); i += stride) source.push_back(frame_world[i]);
    const Normals source_normals = estimate_normals(source, {.k = options_.icp_source_normal_k, .viewpoint = std::nullopt});
    update.icp = icp_point_to_plane(source, points_, normals_, *tree_, Pose::Identity(), options_.icp, source_normals);
    const Pose& correction = update.icp.target_from_source;
    update.icp_applied = static_cast<double>(update.icp.num_inliers) >=
                             options_.icp_min_inlier_fraction * static_cast<double>(source.size()) &&
                         correction.translation().norm() <= options_.icp_max_correction_translation &&
                         rotation_angle(correction.rotation()) <= options_.icp_max_correction_rotation;
    if (update.icp_applied) {
      update.correction = correction;
      update.world_from_cam_refined = correction * world_from_cam;
      frame_world = transform_points(correction, frame_world);
    }
  }
  update.icp_ms = ms_since(icp_start);

  // Merge + voxel grid: the voxel hash adds each frame voxel with its raw-point weight.
  const auto merge_start = Clock::now();
  for (std::size_t i = 0; i < frame_world.size(); ++i) map_.add(frame_world[i], frame.weight(i));
  Points merged = map_.centroids();
  update.merge_ms = ms_since(merge_start);

  // Statistical outlier removal; the same neighbourhoods give the normals.
  const auto outlier_start = Clock::now();
  std::vector<float> mean_distances(merged.size(), 0.0f);
  Normals normals(merged.size(), Eigen::Vector3f::UnitZ());
  const auto normal_k = static_cast<std::size_t>(options_.normal_k);
  for_each_knn(merged, static_cast<std::size_t>(options_.outlier_removal.k),
               [&](std::uint32_t i, std::span<const std::uint32_t> neighbours, std::span<const float> d2) {
                 if (neighbours.empty()) return;
                 double sum = 0.0;
                 for (float v : d2) sum += std::sqrt(v);
                 mean_distances[i] = static_cast<float>(sum / static_cast<double>(d2.size()));
                 if (neighbours.size() < 2) return;
                 std::vector<std::uint32_t> nearest;
                 if (neighbours.size() > normal_k) {
                   std::vector<std::uint32_t> order(neighbours.size());
                   for (std::uint32_t q = 0; q < order.size(); ++q) order[q] = q;
                   std::nth_element(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(normal_k - 1), order.end(),
                                    [&](std::uint32_t a, std::uint32_t b) { return d2[a] < d2[b]; });
                   nearest.reserve(normal_k);
                   for (std::size_t q = 0; q < normal_k; ++q) nearest.push_back(neighbours[order[q]]);
                 } else {
                   nearest.assign(neighbours.begin(), neighbours.end());
                 }
                 normals[i] = neighbourhood_normal(merged, i, nearest);
               });
  const OutlierRemovalResult outliers = classify_outliers(std::move(mean_distances), options_.outlier_removal.std_ratio);
  map_.keep(outliers.inlier);
  points_ = select(merged, outliers.inlier);
  normals_ = select(normals, outliers.inlier);
  tree_ = std::make_unique<KdTree>(points_);
  update.outliers_removed = merged.size() - points_.size();
  update.map_points = points_.size();
  update.outlier_ms = ms_since(outlier_start);
  update.total_ms = update.back_project_ms + ms_since(start);
  return update;
}

}  // namespace orslam::recon
