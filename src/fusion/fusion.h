#pragma once
// Multi-camera fusion in the robot-base frame, the paper's Algorithm 2: every
// camera's cloud P_c goes to the base frame (rig_frames.h), ICP aligns each onto
// the clouds fused so far (the first camera is the reference), then merge, voxel
// grid and statistical outlier removal give P_global. Reprojection into camera c
// uses global_from_cam_c = correction_c * base_from_cam_c(t).
//
// Ours, after the paper's steps: every keyframe of every camera votes on the fused
// voxels of the other cameras' clouds that it sees (recon/label_evidence.h), so one
// camera's mistake (a patch of floor its network took for table) is voted out by the
// other camera's views of it.
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "geometry/camera.h"

#include "recon/icp.h"
#include "recon/label_evidence.h"
#include "recon/objects.h"
#include "recon/outlier_removal.h"
#include "recon/voxel_grid.h"

namespace orslam::fusion {

struct CameraCloud {
  std::string name;
  recon::Points points;     // in the frame given by base_from_points
  Pose base_from_points;    // e.g. base_from_world_c(t) for a SLAM-world cloud
  recon::Normals normals;   // optional, one per point (the semantic map has them): spares their estimation
};

// One keyframe's view for the label evidence.
struct EvidenceView {
  std::size_t cloud = 0;                 // index of the CameraCloud whose frame points_from_cam refers to
  Pose points_from_cam = Pose::Identity();
  PinholeCamera camera;
  double depth_scale = 1000.0;
  cv::Mat depth, mask;  // CV_16UC1 (depth_scale) or CV_32FC1 metres; CV_8UC1 non-zero = table
};

struct FusionOptions {
  recon::VoxelGridOptions voxel_grid;           // paper: 10 mm
  recon::OutlierRemovalOptions outlier_removal;  // paper: k = 100, 3 sigma
  // Ours, as the camera maps' (semantic_map.h): the threshold never below a flat surface's
  // corner's d_i at the voxel size.
  bool outlier_corner_floor = true;
  recon::IcpOptions icp;
  bool use_icp = true;
  std::size_t icp_min_points = 300;          // both clouds need this many points
  std::size_t icp_max_source_points = 4000;  // evenly subsampled
  int normal_k = 20;
  recon::IcpAcceptance icp_acceptance{.min_inlier_fraction = 0.2};  // moved at most 10 cm, 10 degrees
  // Ours: the keyframes vote on the fused voxels, each vote weighted by its view angle.
  recon::LabelEvidenceOptions label_evidence{.weight_by_view_angle = true};
  // A camera's keyframes already voted on its cloud in its own map (recon/semantic_map.h),
  // where a later view that sees table creates again what an earlier one voted out
  // (e.g. the table's far edge, missed by the network while the camera was far away).
  // Counting those views again here undid that. false: a view votes only on the voxels
  // its own camera's cloud lacks (those every cloud holds get no votes).
  bool own_camera_votes = false;
  // Ours: the table is one object (objects.h). Objects with fewer than
  // min_fraction of the largest one's points leave the fused cloud (a patch of
  // floor several views took for table); 0 keeps every object. The table's pedestal is
  // an object of its own too (the drapes end more than 10 cm above it): 19.8-27% of the
  // largest on 4 sequences, the floor patches at most 3.5%. A fifth of the largest cut
  // the pedestal on a 320x240 rig (BASE fused DICE 0.908, SLAM 0.971; 0.979 with a
  // tenth); 12 other sequences gave the same outputs with both. Objects apart from the
  // table by more than about far_gap need far_min_fraction (ObjectRule).
  recon::ObjectRule objects{.gap = 0.05, .min_fraction = 0.1};
  // With one camera's cloud, nothing links a part of the table that camera sees apart
  // from the rest (past a person or the instrument tray), as the other cameras' clouds
  // do in a multi-camera fusion: the camera map's own, looser filter applies
  // (semantic_map.h), with the far rule above. With the filter above, OP-only runs of 4
  // sequences lost 0.002-0.025 fused DICE below SLAM DICE.
  double single_camera_object_gap = 0.1;
  double single_camera_min_object_fraction = 0.05;
  recon::ObjectRule single_camera_objects() const;
  // One camera's cloud passed Algorithm 1's outlier removal in its own map; a second pass
  // over it, voxelized again in the base frame (a quarter fewer points, sparser at the
  // edges), cut the top's edges: single-camera runs' fused DICE fell 0.004-0.005 below
  // their SLAM DICE (BASE-only and OP-only rigs, dynamic 3301). false: no second pass.
  bool single_camera_outlier_removal = false;
  void validate() const;
};

struct CameraAlignment {
  std::string name;
  recon::IcpResult icp;   // iterations = 0 when ICP did not run (reference camera, too few points)
  bool icp_applied = false;
  Pose correction = Pose::Identity();  // global_from_base as this camera's calibration put it
  std::size_t points = 0;
};

struct FusionResult {
  recon::Points points;  // P_global, robot-base frame
  std::vector<CameraAlignment> cameras;
  std::size_t outliers_removed = 0;
  std::size_t contradicted_removed = 0;  // voxels the views voted out
  std::size_t detached_removed = 0;      // voxels of small objects apart from the table
  double total_ms = 0.0;
};

FusionResult fuse_clouds(const std::vector<CameraCloud>& clouds, const FusionOptions& options = {},
                         const std::vector<EvidenceView>& views = {});

}  // namespace orslam::fusion
