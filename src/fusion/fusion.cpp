#include "fusion/fusion.h"

#include <algorithm>
#include <chrono>

#include <fmt/format.h>

#include "core/error.h"
#include "recon/knn_grid.h"
#include "recon/normals.h"
#include "recon/objects.h"

namespace orslam::fusion {

recon::ObjectRule FusionOptions::single_camera_objects() const {
  recon::ObjectRule rule = objects;
  rule.gap = single_camera_object_gap;
  rule.min_fraction = single_camera_min_object_fraction;
  return rule;
}

void FusionOptions::validate() const {
  voxel_grid.validate();
  outlier_removal.validate();
  icp.validate();
  label_evidence.validate();
  if (normal_k < 2) throw ConfigError(fmt::format("fusion normal_k = {} must be at least 2", normal_k));
  if (icp_max_source_points < 1) throw ConfigError("fusion icp_max_source_points must be at least 1");
  objects.validate("fusion");
  single_camera_objects().validate("fusion", "single_camera_");
  icp_acceptance.validate("fusion");
}

FusionResult fuse_clouds(const std::vector<CameraCloud>& clouds, const FusionOptions& options,
                         const std::vector<EvidenceView>& views) {
  options.validate();
  const auto start = std::chrono::steady_clock::now();
  FusionResult result;
  recon::VoxelAccumulator merged(options.voxel_grid);
  std::size_t total_points = 0;  // at most one voxel each
  for (const CameraCloud& cloud : clouds) total_points += cloud.points.size();
  merged.reserve(total_points);
  // The ICP target: the clouds aligned so far, with their own normals when all have them.
  recon::Points aligned_points;
  recon::Normals aligned_normals;
  bool aligned_have_normals = true;
  std::vector<std::vector<std::uint8_t>> in_cloud(clouds.size());  // per camera, per merged voxel: its cloud has points there
  for (const CameraCloud& cloud : clouds) {
    CameraAlignment alignment;
    alignment.name = cloud.name;
    alignment.points = cloud.points.size();
    if (!cloud.normals.empty() && cloud.normals.size() != cloud.points.size()) {
      throw DegenerateInputError(fmt::format("camera {}: {} normals for {} points", cloud.name, cloud.normals.size(),
                                             cloud.points.size()));
    }
    recon::Points points_base = recon::transform_points(cloud.base_from_points, cloud.points);
    if (options.use_icp && merged.size() >= options.icp_min_points && points_base.size() >= options.icp_min_points) {
      recon::Points estimated_points;  // without normals: the merged voxels, normals estimated
      recon::Normals estimated_normals;
      if (!aligned_have_normals) {
        estimated_points = merged.centroids();
        estimated_normals = recon::estimate_normals(estimated_points, {.k = options.normal_k, .viewpoint = std::nullopt});
      }
      const recon::Points& target = aligned_have_normals ? aligned_points : estimated_points;
      const recon::Normals& target_normals = aligned_have_normals ? aligned_normals : estimated_normals;
      const std::size_t stride = (points_base.size() + options.icp_max_source_points - 1) / options.icp_max_source_points;
      // The source's normals for ICP's normal-angle test: the cloud's own (a camera map's,
      // from its k = 100 neighbourhoods), else estimated on the subsample.
      const Eigen::Matrix3f base_rotation = cloud.base_from_points.rotation().cast<float>();
      recon::Points source;
      recon::Normals source_normals;
      for (std::size_t i = 0; i < points_base.size(); i += stride) {
        source.push_back(points_base[i]);
        if (!cloud.normals.empty()) source_normals.push_back(base_rotation * cloud.normals[i]);
      }
      if (cloud.normals.empty()) source_normals = recon::estimate_normals(source, {.k = 10, .viewpoint = std::nullopt});
      alignment.icp = recon::icp_point_to_plane(source, target, target_normals, Pose::Identity(), options.icp, source_normals);
      alignment.icp_applied = options.icp_acceptance.accepts(alignment.icp, source);
      if (alignment.icp_applied) {
        alignment.correction = alignment.icp.target_from_source;
        points_base = recon::transform_points(alignment.correction, points_base);
      }
    }
    aligned_have_normals = aligned_have_normals && !cloud.normals.empty();
    if (aligned_have_normals) {
      const Eigen::Matrix3f rotation = (alignment.correction * cloud.base_from_points).rotation().cast<float>();
      aligned_points.insert(aligned_points.end(), points_base.begin(), points_base.end());
      for (const Eigen::Vector3f& n : cloud.normals) aligned_normals.push_back(rotation * n);
    }
    std::vector<std::uint8_t>& mine = in_cloud[result.cameras.size()];
    for (const Eigen::Vector3f& p : points_base) {
      if (!p.allFinite()) continue;
      const std::uint32_t voxel = merged.add(p);
      if (voxel >= mine.size()) mine.resize(merged.size(), 0);
      mine[voxel] = 1;
    }
    result.cameras.push_back(alignment);
  }
  for (std::vector<std::uint8_t>& mine : in_cloud) mine.resize(merged.size(), 0);
  const bool one_camera =
      std::count_if(clouds.begin(), clouds.end(), [](const CameraCloud& c) { return !c.points.empty(); }) == 1;
  // Outlier removal (not again on one camera's cloud: single_camera_outlier_removal); the same
  // k = 100 neighbourhoods give the normals for the label evidence.
  const recon::Points centroids = merged.centroids();
  std::vector<float> mean_distances(centroids.size(), 0.0f);
  recon::Normals normals(centroids.size(), Eigen::Vector3f::UnitZ());
  const bool want_normals = options.label_evidence.enabled && !views.empty();
  const bool remove_outliers = !one_camera || options.single_camera_outlier_removal;
  const auto normal_k = static_cast<std::size_t>(options.normal_k);
  if (remove_outliers || want_normals) {
    recon::for_each_knn_summary(
        centroids, static_cast<std::size_t>(options.outlier_removal.k), want_normals ? normal_k : 0,
        [&](std::uint32_t i, const recon::KnnSummary& neighbourhood) {
          mean_distances[i] = recon::mean_neighbour_distance(neighbourhood);
          if (want_normals && neighbourhood.nearest.size() >= 2) {
            normals[i] = recon::neighbourhood_normal(centroids, i, neighbourhood.nearest);
          }
        });
  }
  std::vector<std::uint8_t> inlier(centroids.size(), 1);
  if (remove_outliers) {
    const double floor = recon::outlier_threshold_floor(options.outlier_corner_floor, options.outlier_removal.k,
                                                        options.voxel_grid.voxel_size);
    inlier = recon::classify_outliers(std::move(mean_distances), options.outlier_removal.std_ratio, floor).inlier;
  }
  result.points = recon::select(centroids, inlier);
  result.outliers_removed = centroids.size() - result.points.size();
  if (want_normals) {
    normals = recon::select(normals, inlier);
    // Per camera, the fused voxels its views vote on: those its own cloud lacks.
    std::vector<std::vector<std::uint8_t>> voted_by(clouds.size());
    for (std::size_t c = 0; c < clouds.size() && !options.own_camera_votes; ++c) {
      voted_by[c] = recon::select(in_cloud[c], inlier);
      for (std::uint8_t& flag : voted_by[c]) flag = flag ? 0 : 1;
    }
    std::vector<recon::LabelVotes> votes(result.points.size());
    for (const EvidenceView& view : views) {
      if (view.cloud >= clouds.size()) {
        throw DegenerateInputError(fmt::format("evidence view of cloud {} but {} clouds", view.cloud, clouds.size()));
      }
      const Pose global_from_cam =
          result.cameras[view.cloud].correction * clouds[view.cloud].base_from_points * view.points_from_cam;
      recon::add_label_votes(result.points, normals, view.camera, global_from_cam.inverse(), view.depth, view.depth_scale,
                             view.mask, options.label_evidence, votes,
                             options.own_camera_votes ? nullptr : &voted_by[view.cloud]);
    }
    const std::size_t before = result.points.size();
    result.points = recon::select(result.points, recon::uncontradicted(votes));
    result.contradicted_removed = before - result.points.size();
  }
  const recon::ObjectRule object_rule = one_camera ? options.single_camera_objects() : options.objects;
  if (!object_rule.keeps_everything() && !result.points.empty()) {
    const std::size_t before = result.points.size();
    result.points = recon::select(result.points, recon::kept_objects(result.points, object_rule));
    result.detached_removed = before - result.points.size();
  }
  result.total_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace orslam::fusion
