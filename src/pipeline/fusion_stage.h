#pragma once
// The cross-camera share of `orslam run`: multi-camera fusion in the robot-base
// frame (Algorithm 2, fusion/fusion.h) replayed over the keyframes of all cameras in
// time order, fusing after every n-th keyframe (default: each) and at the end, with the table
// geometry of each fused cloud (issue 8: "per keyframe") and the growth of every
// cloud for the completeness curve (the paper's Fig. 6). A live run fuses the
// keyframes as they come instead (live_fusion.h) and leaves only the final fusion here.
#include <optional>
#include <utility>
#include <vector>

#include "fusion/fusion.h"
#include "fusion/table_geometry.h"
#include "io/rig.h"
#include "io/trajectory.h"
#include "pipeline/camera_stage.h"
#include "pipeline/pipeline_options.h"

namespace orslam::pipeline {

struct FusionStep {
  double timestamp = 0.0;
  std::string camera;                     // whose keyframe this is
  std::vector<std::size_t> camera_points;  // size of every camera's cloud (rig order) after it
  std::size_t fused_points = 0;           // of the latest fusion (this step's when fused)
  bool fused = false;
  std::optional<fusion::TableGeometry> table;  // when fused and a table plane was found
  double fusion_ms = 0.0, table_ms = 0.0;
  std::optional<double> latency_ms;  // live runs: from the keyframe's arrival to its table
};

struct FusedMap {
  double timestamp = 0.0;  // the robot-base frame of the fused cloud is the base at this time
  fusion::FusionResult fusion;
  std::optional<fusion::TableGeometry> table;
  std::string no_table;  // without a table: why (a fused cloud without a horizontal top, say)
  // Per camera (rig order): global_from_world_c, mapping its SLAM world into the fused
  // frame at `timestamp`; nullopt when the camera took no part.
  std::vector<std::optional<Pose>> global_from_world;
  std::vector<FusionStep> steps;
};

// The robot-base frame from the SLAM world of each camera at time t: from its pose and
// the kinematics at each tracked frame, interpolated between the two around t (also
// where tracking was lost at t), at most 0.1 s beyond its first and last. nullopt when the
// camera has no pose near t, those frames lie outside the kinematics, or it has no place
// on its mount (cam_from_mount, from camera_on_mount in io/rig.h).
std::optional<Pose> base_from_world_at(Mount mount, const std::optional<Pose>& cam_from_mount,
                                       const Trajectory& kinematics, const Trajectory& trajectory, double t);

// The steps of `camera` whose keyframe views a fusion at time t takes for its label
// evidence, as [first, end): those up to t (every one for the final fusion), of them the
// last max_views (0: all).
std::pair<std::size_t, std::size_t> evidence_steps(const CameraResult& camera, double t, bool final_fusion,
                                                   int max_views);

// fused_live: the keyframes a live run fused as they came (live_fusion.h); the others
// are not fused again. Null: every fusion_every_keyframes-th keyframe is fused here.
// Each in the base frame at its own time; the final fusion, of every camera's final
// cloud, in the base frame at FusedMap::timestamp.
FusedMap run_fusion(const RigSequence& sequence, const RigExtrinsics& calibration,
                    const std::vector<CameraResult>& cameras, const PipelineOptions& options,
                    const std::vector<FusionStep>* fused_live = nullptr);

// The fusion of camera `camera`'s keyframe at time t: every camera's cloud and keyframes
// as they stood at t, placed with its trajectory's pose at t.
FusionStep fuse_keyframe(const RigSequence& sequence, const RigExtrinsics& calibration,
                         const std::vector<CameraResult>& cameras, const PipelineOptions& options, std::size_t camera,
                         double t);

// The table's pose in the robot-base frame after each fusion, in time order: each
// keyframe's fusion that found a table (of keyframes at the same time, the later fusion,
// which takes them all) and the final fusion, in place of a keyframe's at its time (the
// final fusion's time is the last one every camera tracked: keyframes of other cameras
// may come after it).
Trajectory table_poses(const FusedMap& fused);

// Camera c's pose in its own SLAM world at time t from another camera d of the rig:
// d's world in the base frame (base_from_world_at, so also where d too was lost at t),
// c's mount's calibration and the kinematics at t place c in the fused frame, and
// fused.global_from_world[c] brings it into c's world. For the frames c's own tracking
// lost. nullopt when c or every other camera has no place in the fused frame or no pose
// near t.
std::optional<Pose> world_from_camera_by_rig(const RigSequence& sequence, const RigExtrinsics& calibration,
                                             const std::vector<CameraResult>& cameras, const FusedMap& fused,
                                             std::size_t c, double t);

}  // namespace orslam::pipeline
