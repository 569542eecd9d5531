#include "fusion/fusion.h"

#include <chrono>

#include <fmt/format.h>

#include "core/error.h"
#include "recon/kdtree.h"
#include "recon/normals.h"

namespace orslam::fusion {

void FusionOptions::validate() const {
  voxel_grid.validate();
  outlier_removal.validate();
  icp.validate();
  label_evidence.validate();
  if (normal_k < 2) throw ConfigError(fmt::format("fusion normal_k = {} must be at least 2", normal_k));
  if (icp_max_source_points < 1) throw ConfigError("fusion icp_max_source_points must be at least 1");
  if (!(icp_min_inlier_fraction >= 0.0 && icp_min_inlier_fraction <= 1.0)) {
    throw ConfigError(fmt::format("fusion icp_min_inlier_fraction = {} must lie in [0, 1]", icp_min_inlier_fraction));
  }
  if (!(icp_max_correction_translation > 0.0) || !(icp_max_correction_rotation > 0.0)) {
    throw ConfigError("fusion icp correction limits must be positive");
  }
}

FusionResult fuse_clouds(const std::vector<CameraCloud>& clouds, const FusionOptions& options,
                         const std::vector<EvidenceView>& views) {
  options.validate();
  const auto start = std::chrono::steady_clock::now();
  FusionResult result;
  recon::VoxelAccumulator merged(options.voxel_grid);
  for (const CameraCloud& cloud : clouds) {
    CameraAlignment alignment;
    alignment.name = cloud.name;
    alignment.points = cloud.points.size();
    recon::Points points_base = recon::transform_points(cloud.base_from_points, cloud.points);
    if (options.use_icp && merged.size() >= options.icp_min_points && points_base.size() >= options.icp_min_points) {
      const recon::Points target = merged.centroids();
      const recon::Normals target_normals = recon::estimate_normals(target, {.k = options.normal_k, .viewpoint = std::nullopt});
      const recon::KdTree tree(target);
      const std::size_t stride = (points_base.size() + options.icp_max_source_points - 1) / options.icp_max_source_points;
      recon::Points source;
      for (std::size_t i = 0; i < points_base.size(); i += stride) source.push_back(points_base[i]);
      const recon::Normals source_normals = recon::estimate_normals(source, {.k = 10, .viewpoint = std::nullopt});
      alignment.icp = recon::icp_point_to_plane(source, target, target_normals, tree, Pose::Identity(), options.icp,
                                                source_normals);
      const Pose& correction = alignment.icp.target_from_source;
      alignment.icp_applied =
          static_cast<double>(alignment.icp.num_inliers) >= options.icp_min_inlier_fraction * static_cast<double>(source.size()) &&
          correction.translation().norm() <= options.icp_max_correction_translation &&
          rotation_angle(correction.rotation()) <= options.icp_max_correction_rotation;
      if (alignment.icp_applied) {
        alignment.correction = correction;
        points_base = recon::transform_points(correction, points_base);
      }
    }
    merged.add(points_base);
    result.cameras.push_back(alignment);
  }
  const recon::Points centroids = merged.centroids();
  const recon::OutlierRemovalResult outliers = recon::statistical_outliers(centroids, options.outlier_removal);
  result.points = recon::select(centroids, outliers.inlier);
  result.outliers_removed = centroids.size() - result.points.size();
  if (options.label_evidence.enabled && !views.empty()) {
    std::vector<recon::LabelVotes> votes(result.points.size());
    const recon::Normals normals = recon::estimate_normals(result.points, {.k = options.normal_k, .viewpoint = std::nullopt});
    for (const EvidenceView& view : views) {
      if (view.cloud >= clouds.size()) {
        throw DegenerateInputError(fmt::format("evidence view of cloud {} but {} clouds", view.cloud, clouds.size()));
      }
      const Pose global_from_cam =
          result.cameras[view.cloud].correction * clouds[view.cloud].base_from_points * view.points_from_cam;
      recon::add_label_votes(result.points, normals, view.camera, global_from_cam.inverse(), view.depth, view.depth_scale,
                             view.mask, options.label_evidence, votes);
    }
    std::vector<std::uint8_t> keep(votes.size());
    for (std::size_t i = 0; i < votes.size(); ++i) keep[i] = votes[i].contradicted() ? 0 : 1;
    const std::size_t before = result.points.size();
    result.points = recon::select(result.points, keep);
    result.contradicted_removed = before - result.points.size();
  }
  result.total_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace orslam::fusion
