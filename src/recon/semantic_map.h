#pragma once
// Per-camera semantic map of one object class (the OR table), the paper's
// Algorithm 1. Per keyframe:
//   refined mask ∩ valid depth -> back-project (every pixel_stride-th pixel) ->
//   pre-voxelize (weights kept) -> world frame with the SLAM pose world_from_cam ->
//   point-to-plane ICP onto the existing map (<= 10 iterations) -> merge ->
//   voxel grid (10 mm) -> statistical outlier removal (k = 100, 3 sigma) = P_c.
// The map is a voxel hash of running centroid sums, so merge + voxel grid cost one
// hash look-up per new point. Voxelizing before the outlier removal (the paper does
// it after) keeps the removal on one point per voxel instead of every raw point; it
// yields the same kind of cloud at a fraction of the cost. Normals for the next ICP
// come from the outlier-removal neighbourhoods (nearest normal_k of the k).
#include <opencv2/core.hpp>

#include "recon/depth_points.h"
#include "recon/icp.h"
#include "recon/kdtree.h"
#include "recon/outlier_removal.h"
#include "recon/voxel_grid.h"

namespace orslam::recon {

struct SemanticMapOptions {
  BackProjectionOptions back_projection{.pixel_stride = 2};
  VoxelGridOptions voxel_grid;           // paper: 10 mm
  OutlierRemovalOptions outlier_removal;  // paper: k = 100, 3 sigma
  IcpOptions icp;                         // paper: <= 10 iterations
  bool use_icp = true;
  std::size_t icp_min_map_points = 300;      // smaller maps: the SLAM pose is used as is
  std::size_t icp_max_source_points = 3000;  // evenly subsampled frame voxels for ICP
  int icp_source_normal_k = 10;              // neighbours for the source normals (normal-angle test)
  double icp_min_inlier_fraction = 0.3;      // of the ICP source points, to accept the correction
  double icp_max_correction_translation = 0.10;  // metres; larger corrections are rejected
  double icp_max_correction_rotation = 0.17;     // radians (~10 degrees)
  int normal_k = 20;                              // <= outlier_removal.k
  void validate() const;
};

struct KeyframeUpdate {
  std::size_t frame_points = 0;   // back-projected pixels
  std::size_t frame_voxels = 0;   // after pre-voxelization
  IcpResult icp;                  // iterations = 0 when ICP did not run
  bool icp_applied = false;
  Pose correction = Pose::Identity();  // world_from_slam_world: applied to the frame's points
  Pose world_from_cam_refined = Pose::Identity();
  std::size_t outliers_removed = 0;
  std::size_t map_points = 0;
  double back_project_ms = 0.0, icp_ms = 0.0, merge_ms = 0.0, outlier_ms = 0.0, total_ms = 0.0;
};

class SemanticMap {
 public:
  SemanticMap(const PinholeCamera& camera, double depth_scale, const SemanticMapOptions& options = {});

  // depth: CV_16UC1 (depth_scale) or CV_32FC1 metres; mask: CV_8UC1, non-zero = table.
  KeyframeUpdate integrate(const cv::Mat& depth, const cv::Mat& mask, const Pose& world_from_cam);
  // Adds points already in the world frame (same steps after back-projection).
  KeyframeUpdate integrate_points(const Points& points_world, const Pose& world_from_cam);

  const Points& points() const { return points_; }    // P_c, world frame
  const Normals& normals() const { return normals_; }
  std::size_t size() const { return points_.size(); }
  const SemanticMapOptions& options() const { return options_; }
  void clear();

 private:
  KeyframeUpdate integrate_voxels(const VoxelAccumulator& frame, const Pose& world_from_cam, KeyframeUpdate update);

  SemanticMapOptions options_;
  DepthBackProjector projector_;
  VoxelAccumulator map_;
  Points points_;
  Normals normals_;
  std::unique_ptr<KdTree> tree_;  // over points_, for the next ICP
};

}  // namespace orslam::recon
