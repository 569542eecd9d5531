#include "recon/semantic_map.h"

#include <algorithm>
#include <array>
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
  label_evidence.validate();
  if (normal_k < 2 || normal_k > outlier_removal.k) {
    throw ConfigError(fmt::format("normal_k = {} must lie in [2, outlier_removal.k = {}]", normal_k, outlier_removal.k));
  }
  if (!(outlier_motion_tolerance >= 0.0)) throw ConfigError("outlier_motion_tolerance must be non-negative");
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
  mean_distance_.clear();
  kth_distance_.clear();
  reference_.clear();
  votes_.clear();
  changes_.clear();
  change_radius_ = 0.0f;
}

std::vector<std::uint8_t> SemanticMap::dirty_voxels(const Points& merged, std::size_t old_size,
                                                    const std::vector<std::uint32_t>& touched) {
  std::vector<std::uint8_t> dirty(merged.size(), 0);
  Points& changes = changes_;  // removed voxels of the last keyframe, then this keyframe's changes
  for (std::size_t j = old_size; j < merged.size(); ++j) dirty[j] = 1, changes.push_back(merged[j]);
  const auto tolerance = static_cast<float>(options_.outlier_motion_tolerance);
  for (std::uint32_t j : touched) {
    if (j >= old_size || dirty[j]) continue;
    if ((merged[j] - reference_[j]).norm() > tolerance) {
      dirty[j] = 1;
      changes.push_back(reference_[j]);
      changes.push_back(merged[j]);
    }
  }
  if (options_.incremental_outlier_removal && change_radius_ > 0.0f) {
    // Cells of size R / 2 holding a change, dilated by two cells: every voxel whose
    // k-th distance is at most R and that has a change within it lies in one of them.
    const float inverse = 2.0f / change_radius_;
    VoxelIndex dilated(changes.size() * 16);
    for (const auto& c : changes) {
      const Eigen::Vector3i cell = voxel_coordinates(c, inverse);
      for (int dx = -2; dx <= 2; ++dx) {
        for (int dy = -2; dy <= 2; ++dy) {
          for (int dz = -2; dz <= 2; ++dz) dilated.insert(pack_voxel(cell + Eigen::Vector3i(dx, dy, dz)), 0);
        }
      }
    }
    for (std::size_t j = 0; j < old_size; ++j) {
      if (dirty[j]) continue;
      dirty[j] = kth_distance_[j] > change_radius_ ||
                 dilated.find(pack_voxel(voxel_coordinates(merged[j], inverse))) != VoxelIndex::kNone;
    }
  } else {
    std::fill(dirty.begin(), dirty.end(), 1);
  }
  changes.clear();
  return dirty;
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
  return integrate_voxels(frame, world_from_cam, update, depth, mask);
}

KeyframeUpdate SemanticMap::integrate_points(const Points& points_world, const Pose& world_from_cam) {
  const auto start = Clock::now();
  KeyframeUpdate update;
  update.frame_points = points_world.size();
  VoxelAccumulator frame(options_.voxel_grid);
  frame.add(transform_points(world_from_cam.inverse(), points_world));
  update.back_project_ms = ms_since(start);
  return integrate_voxels(frame, world_from_cam, update, cv::Mat(), cv::Mat());
}

std::size_t SemanticMap::remove_contradicted(const cv::Mat& depth, const cv::Mat& mask, const Pose& world_from_cam) {
  add_label_votes(points_, normals_, projector_.camera(), world_from_cam.inverse(), depth, projector_.depth_scale(), mask,
                  options_.label_evidence, votes_);
  std::vector<std::uint8_t> keep(points_.size(), 1);
  for (std::size_t i = 0; i < points_.size(); ++i) keep[i] = votes_[i].contradicted() ? 0 : 1;
  return keep_voxels(keep);
}

std::size_t SemanticMap::keep_voxels(const std::vector<std::uint8_t>& keep) {
  std::size_t removed = 0;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    if (keep[i]) continue;
    ++removed;
    changes_.push_back(points_[i]);  // its neighbours' statistics change at the next keyframe
  }
  if (removed == 0) return 0;
  map_.keep(keep);
  points_ = select(points_, keep);
  normals_ = select(normals_, keep);
  mean_distance_ = select(mean_distance_, keep);
  kth_distance_ = select(kth_distance_, keep);
  reference_ = select(reference_, keep);
  votes_ = select(votes_, keep);
  return removed;
}

KeyframeUpdate SemanticMap::integrate_voxels(const VoxelAccumulator& frame, const Pose& world_from_cam,
                                             KeyframeUpdate update, const cv::Mat& depth, const cv::Mat& mask) {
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

  const auto evidence_start = Clock::now();
  if (options_.label_evidence.enabled && !depth.empty() && !points_.empty()) {
    update.contradicted_removed = remove_contradicted(depth, mask, update.world_from_cam_refined);
  }
  update.evidence_ms = ms_since(evidence_start);

  // Merge + voxel grid: the voxel hash adds each frame voxel with its raw-point weight.
  const auto merge_start = Clock::now();
  const std::size_t old_size = map_.size();
  std::vector<std::uint32_t> touched(frame_world.size());
  for (std::size_t i = 0; i < frame_world.size(); ++i) touched[i] = map_.add(frame_world[i], frame.weight(i));
  const Points merged = map_.centroids();
  votes_.resize(merged.size());
  update.merge_ms = ms_since(merge_start);

  // Statistical outlier removal, recomputed where neighbourhoods changed; the same
  // neighbourhoods give the normals.
  const auto outlier_start = Clock::now();
  const std::vector<std::uint8_t> dirty = dirty_voxels(merged, old_size, touched);
  mean_distance_.resize(merged.size(), 0.0f);
  kth_distance_.resize(merged.size(), 0.0f);
  reference_.resize(merged.size());
  normals_.resize(merged.size(), Eigen::Vector3f::UnitZ());
  const auto normal_k = static_cast<std::size_t>(options_.normal_k);
  for_each_knn(
      merged, static_cast<std::size_t>(options_.outlier_removal.k),
      [&](std::uint32_t i, std::span<const std::uint32_t> neighbours, std::span<const float> d2) {
        reference_[i] = merged[i];
        if (neighbours.empty()) return;
        double sum = 0.0;
        float kth = 0.0f;
        for (float v : d2) sum += std::sqrt(v), kth = std::max(kth, v);
        mean_distance_[i] = static_cast<float>(sum / static_cast<double>(d2.size()));
        kth_distance_[i] = std::sqrt(kth);
        if (neighbours.size() < 2) return;
        std::array<std::pair<float, std::uint32_t>, 128> buffer;
        std::vector<std::pair<float, std::uint32_t>> heap_buffer;
        std::span<std::pair<float, std::uint32_t>> pairs;
        if (neighbours.size() <= buffer.size()) {
          pairs = std::span(buffer.data(), neighbours.size());
        } else {
          heap_buffer.resize(neighbours.size());
          pairs = heap_buffer;
        }
        for (std::size_t q = 0; q < neighbours.size(); ++q) pairs[q] = {d2[q], neighbours[q]};
        const std::size_t count = std::min(normal_k, pairs.size());
        std::nth_element(pairs.begin(), pairs.begin() + static_cast<std::ptrdiff_t>(count - 1), pairs.end());
        std::array<std::uint32_t, 128> nearest_buffer;
        std::vector<std::uint32_t> nearest_heap;
        std::span<std::uint32_t> nearest;
        if (count <= nearest_buffer.size()) {
          nearest = std::span(nearest_buffer.data(), count);
        } else {
          nearest_heap.resize(count);
          nearest = nearest_heap;
        }
        for (std::size_t q = 0; q < count; ++q) nearest[q] = pairs[q].second;
        normals_[i] = neighbourhood_normal(merged, i, nearest);
      },
      &dirty);
  for (std::uint8_t d : dirty) update.outlier_recomputed += d;
  const OutlierRemovalResult outliers = classify_outliers(mean_distance_, options_.outlier_removal.std_ratio);
  points_ = merged;
  update.outliers_removed = keep_voxels(outliers.inlier);
  // R: the 95th percentile of the k-th distances; the few larger ones are recomputed every time.
  if (!kth_distance_.empty()) {
    std::vector<float> sorted = kth_distance_;
    const std::size_t at = sorted.size() * 95 / 100;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(at), sorted.end());
    change_radius_ = std::max(sorted[at], static_cast<float>(options_.voxel_grid.voxel_size));
  }
  tree_ = std::make_unique<KdTree>(points_);
  update.map_points = points_.size();
  update.outlier_ms = ms_since(outlier_start);
  update.total_ms = update.back_project_ms + ms_since(start);
  return update;
}

}  // namespace orslam::recon
