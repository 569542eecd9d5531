#pragma once
// Reprojection of the final clouds into the evaluated frames (the refined masks the
// pipeline hands on) and the evaluation-only work of `orslam run`: the network on
// evaluated frames that were no keyframes, DICE against the sequence's labels, and the
// true table surface from the rig's ground truth.
#include <filesystem>
#include <functional>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "eval/dice.h"
#include "io/run_length_mask.h"
#include "io/rig.h"
#include "pipeline/camera_stage.h"
#include "pipeline/pipeline_options.h"
#include "recon/point_cloud.h"
#include "segmentation/segmenter.h"

namespace orslam::pipeline {

struct FrameMasks {
  std::size_t frame_index = 0;
  double timestamp = 0.0;
  bool tracked = false;  // false: no SLAM pose; both masks are the refined network mask (empty without one),
  bool fused_by_rig = false;  // or the fused one is the fused cloud seen from the rig's pose
  RunLengthMask slam, fused;  // CV_8UC1, kOrTable where the cloud is visible
  double reproject_ms = 0.0;
};

// The camera's pose in its SLAM world at a time, from the rest of the rig (empty: none).
using RigPose = std::function<std::optional<Pose>(double timestamp)>;

// Every options.evaluation.dice_stride-th frame. fused_world: the fused cloud in the
// camera's SLAM world; null when the fusion could not place the camera (no calibration
// or kinematics for it), whose fused masks are then its SLAM masks. A frame SLAM lost
// gets its fused mask from rig_pose when that has one (world_from_camera_by_rig), its
// SLAM mask from the network. step: called after each frame (progress).
std::vector<FrameMasks> reproject_camera(const RigCameraStream& stream, const CameraResult& camera,
                                         const recon::Points* fused_world, const PipelineOptions& options,
                                         const RigPose& rig_pose = {}, const std::function<void()>& step = {});

struct CameraDice {
  std::optional<DiceSummary> network, slam, fused;  // nullopt without ground-truth labels
  std::vector<double> network_eval_ms;               // network runs for scoring only
};

// Writes DIR/masks/{network,slam,fused}/<timestamp>.png and scores them (table class);
// step after each frame.
CameraDice evaluate_camera_masks(const RigCameraStream& stream, const CameraResult& camera,
                                 const std::vector<FrameMasks>& masks, Segmenter& segmenter,
                                 const std::filesystem::path& camera_out_dir, const std::function<void()>& step = {});

// The true table surface in the ground-truth world (room) frame: ground-truth table
// labels (eroded) with the measured depth and the ground-truth camera poses, voxelized.
// nullopt when no camera has labels and ground-truth poses. step: after each of the
// true_surface_frames it reads.
std::optional<recon::Points> true_table_surface(const RigSequence& sequence, const EvaluationOptions& options,
                                                const std::function<void()>& step = {});
std::size_t true_surface_frames(const RigSequence& sequence, const EvaluationOptions& options);

// room_from_base(t) from base_groundtruth.txt (world_from_marker) and the rig's marker_from_base.
std::optional<Pose> room_from_base_at(const RigSequence& sequence, double t);

// Fraction of points within tolerance (metres, > 0) of a truth point.
double fraction_within(const recon::Points& points, const recon::Points& truth, double tolerance);

}  // namespace orslam::pipeline
