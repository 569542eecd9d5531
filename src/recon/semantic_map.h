#pragma once
// Per-camera semantic map of one object class (the OR table), the paper's
// Algorithm 1. Per keyframe:
//   refined mask ∩ valid depth -> back-project (every pixel_stride-th pixel) ->
//   pre-voxelize (weights kept) -> world frame with the SLAM pose world_from_cam ->
//   point-to-plane ICP onto the existing map (<= 10 iterations) -> label evidence
//   (label_evidence.h: the keyframe re-checks the map's voxels it sees) -> merge ->
//   voxel grid (10 mm) -> statistical outlier removal (k = 100, 3 sigma) = P_c.
// The map is a voxel hash of running centroid sums, so merge + voxel grid cost one
// hash look-up per new point. Voxelizing before the outlier removal (the paper does
// it after) keeps the removal on one point per voxel instead of every raw point; it
// yields the same kind of cloud at a fraction of the cost. Normals for the next ICP
// come from the outlier-removal neighbourhoods (nearest normal_k of the k).
//
// The outlier removal deletes only the voxels that fail it on arrival. The threshold
// tightens as the map grows denser elsewhere, so a voxel that passed once may fail later;
// it stays in the map, left out of P_c until it passes again. Deleting it, as the
// paper's removal on the merged cloud does, changes its neighbours' d_i, and whatever
// later keyframes do not see again erodes from its edges inwards, keyframe after
// keyframe: the table's far end, faces seen at a grazing angle (sparser than the voxel
// grid), an edge only one keyframe saw. So P_c is what one removal over all of the map's
// voxels keeps: the same statistic, without the cascade. (With exact labels, on nine
// simulated sequences, the cascade cost 0.002-0.010 of SLAM DICE and the box 5-27 mm of
// its length; with the network's labels SLAM DICE moved by at most 0.002, but for one
// camera of one 1280x720 sequence, -0.006, and fused DICE by -0.001 to +0.002.)
// Label evidence still deletes the voxels it contradicts, hidden or not.
//
// The outlier removal is incremental: a voxel's mean neighbour distance d_i is
// recomputed when it was created, when its own move plus a bound on what creations and
// removals within its neighbourhood did to d_i exceeds outlier_statistic_tolerance (or
// outlier_margin_fraction of its distance below the last threshold, if larger), when
// it may lie above the last threshold, when it has no (k+1)-th neighbour (nothing bounds
// what a new voxel does then) or a removal lands within its reach (after one, reach is
// no longer the (k+1)-th distance), and for every voxel of the regions (16 voxels a
// side) whose turn it is, one in outlier_refresh_interval each keyframe (neighbours'
// sub-millimetre drift is caught by that refresh); see
// dirty_voxels(). The threshold mean + 3 sigma (never below the corner
// floor, outlier_corner_floor) is recomputed over all d_i each keyframe; when it
// drops to within a voxel's bound of its d_i, that d_i is recomputed before the
// verdict. Interval 1 recomputes every voxel every keyframe.
#include <opencv2/core.hpp>

#include "recon/depth_points.h"
#include "recon/icp.h"
#include "recon/label_evidence.h"
#include "recon/objects.h"
#include "recon/outlier_removal.h"
#include "recon/voxel_grid.h"

namespace orslam::recon {

struct SemanticMapOptions {
  BackProjectionOptions back_projection{.pixel_stride = 2};
  VoxelGridOptions voxel_grid;           // paper: 10 mm
  OutlierRemovalOptions outlier_removal;  // paper: k = 100, 3 sigma
  // Ours: the threshold never below a flat surface's corner's d_i at the voxel size
  // (flat_corner_mean_distance). With exact labels mean + 3 sigma cut each new keyframe's
  // outline: on ten sequences SLAM DICE 0.003-0.009 lower, the box up to 63 mm short;
  // the network's labels, whose mistakes widen sigma, mostly pass the floor already.
  bool outlier_corner_floor = true;
  IcpOptions icp;                         // paper: <= 10 iterations
  LabelEvidenceOptions label_evidence;    // ours: keyframes vote on the voxels they see
  bool use_icp = true;
  std::size_t icp_min_map_points = 300;      // smaller maps: the SLAM pose is used as is
  std::size_t icp_max_source_points = 3000;  // evenly subsampled frame voxels for ICP
  // Source normals for the ICP's normal-angle test: from the keyframe's depth image, the
  // pixels icp_source_normal_step away (5 px: ~1.5 cm at 1.5 m; none, so no test, at an
  // edge: DepthBackProjector::image_normals); without an image (integrate_points) from
  // the icp_source_normal_k nearest source points.
  int icp_source_normal_k = 10;
  int icp_source_normal_step = 5;
  double icp_source_normal_max_jump = 0.05;  // metres
  recon::IcpAcceptance icp_acceptance;  // 30% of the source points paired, moved at most 10 cm, 10 degrees
  // A correction must lower the point-to-plane RMSE by this fraction: on a table top
  // seen mostly as one plane, ICP otherwise slides 5-11 mm along it for a 1-6% lower
  // residual (lowlight seed 92, base camera), shifting the map off the surface.
  double icp_min_rmse_reduction = 0.1;
  // Ours, for table_points(): the table is one object (objects.h). Objects with fewer
  // than min_fraction of the largest one's voxels (a dense patch of floor one
  // keyframe's network took for table) are left out; 0 keeps all. Wider and milder than
  // the fusion's: one camera sees parts of the table apart from the rest. Objects apart
  // from it by more than about far_gap need far_min_fraction.
  ObjectRule objects{.gap = 0.1, .min_fraction = 0.05};
  int normal_k = 20;                              // <= outlier_removal.k
  bool incremental_outlier_removal = true;         // false: every voxel, every keyframe
  double outlier_statistic_tolerance = 0.002;      // metres, see above
  double outlier_margin_fraction = 0.1;            // see above
  int outlier_refresh_interval = 16;               // keyframes; see above
  void validate() const;
};

struct KeyframeUpdate {
  std::size_t frame_points = 0;   // back-projected pixels
  std::size_t frame_voxels = 0;   // after pre-voxelization
  IcpResult icp;                  // iterations = 0 when ICP did not run
  bool icp_applied = false;
  Pose correction = Pose::Identity();  // world_from_slam_world: applied to the frame's points
  Pose world_from_cam_refined = Pose::Identity();
  std::size_t outliers_removed = 0;  // new voxels the outlier test rejected: deleted
  std::size_t outliers_hidden = 0;   // older voxels it rejects now: in the map, not in P_c
  std::size_t contradicted_removed = 0;  // voxels the keyframes' views voted out (label evidence)
  std::size_t outlier_recomputed = 0;  // voxels whose neighbourhood statistics were recomputed
  double outlier_threshold = 0.0;      // metres: P_c keeps the voxels whose d_i is at most this
  std::size_t map_points = 0;
  double back_project_ms = 0.0, icp_ms = 0.0, evidence_ms = 0.0, merge_ms = 0.0, outlier_ms = 0.0, total_ms = 0.0;
};

class SemanticMap {
 public:
  SemanticMap(const PinholeCamera& camera, double depth_scale, const SemanticMapOptions& options = {});

  // depth: CV_16UC1 (depth_scale) or CV_32FC1 metres; mask: CV_8UC1, non-zero = table.
  KeyframeUpdate integrate(const cv::Mat& depth, const cv::Mat& mask, const Pose& world_from_cam);
  // Adds points already in the world frame (same steps after back-projection).
  KeyframeUpdate integrate_points(const Points& points_world, const Pose& world_from_cam);

  const Points& points() const { return inlier_points_; }  // P_c, world frame
  // P_c without the objects detached from the table (objects): the camera's
  // own result. The fusion takes all of P_c: another camera's view may link a part.
  Points table_points() const;
  const Normals& normals() const { return inlier_normals_; }
  const Points& voxels() const { return points_; }  // every voxel, the hidden outliers too
  std::size_t size() const { return inlier_points_.size(); }
  const SemanticMapOptions& options() const { return options_; }
  void clear();

 private:
  // depth, mask: the keyframe's view for the label evidence (empty: no votes).
  // frame_: the keyframe's voxels, in the camera frame.
  KeyframeUpdate integrate_voxels(const Pose& world_from_cam, KeyframeUpdate update, const cv::Mat& depth, const cv::Mat& mask);
  // Adds the keyframe's votes and removes the voxels they contradict.
  std::size_t remove_contradicted(const cv::Mat& depth, const cv::Mat& mask, const Pose& world_from_cam);
  // Keeps the voxels flagged non-zero in every per-voxel array (aligned with map_);
  // the removed ones go to changes_. Returns how many were removed.
  std::size_t keep_voxels(const std::vector<std::uint8_t>& keep);

  // Marks the voxels whose neighbourhood may have changed (see the header comment), in dirty_.
  const std::vector<std::uint8_t>& dirty_voxels(const Points& merged, std::size_t old_size);

  SemanticMapOptions options_;
  DepthBackProjector projector_;
  // The keyframe's back-projected points and their voxels: kept between keyframes so
  // their memory is reused (fresh pages cost ~9 us each to fault in on a VM, several ms
  // per keyframe).
  Points frame_points_;
  VoxelAccumulator frame_;
  VoxelAccumulator map_;
  // Every voxel of map_ (same order), the hidden outliers too, and their normals.
  Points points_;
  Normals normals_;
  // The last merged cloud before outlier removal and its normals: the next ICP's target.
  Points icp_target_;
  Normals icp_target_normals_;
  // Per voxel of map_ (same order): cached outlier statistics and the centroid they saw.
  std::vector<float> mean_distance_, reach_distance_;  // d_i and the (k+1)-th distance
  Points reference_;
  std::vector<float> drift_;  // bound on the change of d_i by creations and removals since it was computed
  std::vector<LabelVotes> votes_;
  std::vector<std::uint8_t> keep_;  // the outlier step's flags, kept for their memory
  // P_c and its normals: the voxels of map_ that passed the last outlier test.
  Points inlier_points_;
  Normals inlier_normals_;
  Points changes_;           // removed voxels, to be spread at the next keyframe
  // dirty_voxels' flags and each voxel's block of changes, kept for their memory.
  std::vector<std::uint8_t> dirty_;
  std::vector<std::uint32_t> block_of_;
  std::vector<std::uint8_t> ambiguous_;  // voxels the new threshold lies within the bound of
  float change_radius_ = 0.0f;  // R: coarse cell of the change grid, >= most k-th distances
  float typical_reach_ = 0.0f;  // median (k+1)-th distance at the last keyframe: sizes the kNN grid
  float outlier_threshold_ = 0.0f;  // the last keyframe's mean + 3 sigma
  std::size_t keyframes_integrated_ = 0;
};

}  // namespace orslam::recon
