#pragma once
// Options of `orslam run` (issue 8): the stages' own option structs plus the
// pipeline's. YAML (every key optional); the SLAM keys sit at the top level as in
// `orslam slam --config` (one file serves both commands); a key orslam does not know, at
// the top level or in a section, is an error naming its file, line and full key:
//   orb: {...}, tracking: {...}, mapping: {...}, loop: {...}   (slam/options.h)
//   segmenter: {kind, onnx: {...}, refinement: {disc_radius_px}}  (segmenter_config.h)
//   semantic_map: {voxel_size, outlier_k, outlier_std_ratio, outlier_corner_floor, icp_iterations, pixel_stride, use_icp,
//                  object_gap, min_object_fraction, far_object_gap, far_min_object_fraction,
//                  outlier_statistic_tolerance, outlier_margin_fraction, outlier_refresh_interval, label_evidence,
//                  evidence_depth_tolerance, evidence_depth_tolerance_quadratic}
//   fusion: {voxel_size, outlier_k, outlier_std_ratio, outlier_corner_floor, icp_iterations, use_icp, every_keyframes, max_views_per_camera, object_gap,
//            min_object_fraction, far_object_gap, far_min_object_fraction, single_camera_object_gap,
//            single_camera_min_object_fraction, label_evidence, evidence_view_weighting, own_camera_votes}
//   reprojection: {closing_radius, occlusion_tolerance, occlusion_tolerance_quadratic, reject_seen_through, splat_depth_gap}
//   table: {known_length, known_width, side_beyond, side_spacing, side_corner_margin, side_depth_margin,
//           side_min_seen_fraction}   (table_sides.h; known sizes 0: not known)
//   evaluation: {dice_stride, truth_tolerance}
//   semantic_label_stride: 0 (keyframes only; n: also every n-th frame)
//   keyframe_max_person_fraction: 0.5 (1: every keyframe enters its camera's map)
//   final_keyframe: true
//   sequential: false
//   live: false
//   fuse_during_run: false, fuse_during_run_beyond_s: 300
//   background_priority: idle
//   keyframe_worker_heap_mb: 16
#include <filesystem>

#include <yaml-cpp/yaml.h>

#include "fusion/fusion.h"
#include "fusion/table_geometry.h"
#include "fusion/table_sides.h"
#include "recon/reprojection.h"
#include "recon/semantic_map.h"
#include "segmentation/segmenter_config.h"
#include "slam/options.h"

namespace orslam::pipeline {

struct EvaluationOptions {
  int dice_stride = 5;            // DICE on every n-th frame of each camera (issue 8: at least every fifth)
  double truth_tolerance = 0.01;  // metres: fused points this close to the true table surface count as on it
  int truth_frame_stride = 10;    // frames of each camera back-projected for the true surface
  double truth_voxel_size = 0.004;  // metres: voxel grid of the true surface
  int truth_erode_px = 2;         // ground-truth table labels eroded by this much (mixed depth at edges)
  void validate() const;
};

struct PipelineOptions {
  slam::SlamOptions slam = slam::robot_mounted_slam_options();
  SegmenterConfig segmenter;
  bool segmenter_fallback = true;  // default ONNX model absent: ground-truth labels, with a warning
  recon::SemanticMapOptions semantic_map;
  fusion::FusionOptions fusion;
  // Fuse after every n-th keyframe (of all cameras) and at the end; each fusion gives
  // the table geometry at its time (issue 8: per keyframe). Every keyframe took 0.4 s
  // more pipeline_s than every fourth on 12 seeds (mean 6.1 s, at most 7.2 s).
  int fusion_every_keyframes = 1;
  // The label evidence of a fusion at time t (fusion.h) takes each camera's last n
  // keyframes up to t (0: all of them). All of them made each fusion's votes grow with
  // the run: the OP camera made 17 keyframes per 20 s after docking on a two-minute
  // sequence, so ~3000 views after an hour. There, 16 took the median fusion from 127 to
  // 107 ms with the same fused DICE (+0.00003 BASE, -0.00001 OP; 99.74 -> 99.63% within
  // 10 mm); 10 s sequences, whose cameras make about 20 keyframes, gave the same to
  // 0.0001 even with 8.
  int fusion_max_views_per_camera = 16;
  // Semantic dynamic rejection (--dynamic semantic, crf+semantic) with a network: the
  // network runs on each new keyframe, whose labels keep people out of the landmarks it
  // makes and observes, and, when n > 0, on every n-th frame as well; SLAM keeps
  // landmarks seen on people flagged in between. Keyframes alone (about one frame in 30
  // on the demo) suffice since tracking refuses poses far from the motion prediction
  // (before that, a person filling a moving camera's view pulled its pose in about one
  // threaded run in eight). Lost frames get the network too (their mask is its mask).
  int semantic_label_stride = 0;
  // A keyframe whose network labels are more than this fraction person does not enter
  // its camera's table map (1 keeps all); its votes still count in the fusion. Next to
  // people the network's table labels are least reliable: with a person filling the
  // OP camera's view in its last keyframes, it took the floor around the person's feet
  // for table, and no later keyframe voted that out. Sequential runs, 16 seeds: OP's
  // SLAM DICE on dynamic 344 0.913 -> 0.960, on lowlight 443 0.927 -> 0.968, mean
  // +0.005, fused mean +0.0004; 0.3 also mended lowlight 312 but cost up to 0.012
  // fused DICE elsewhere (keyframes with a person beside the table).
  double keyframe_max_person_fraction = 0.5;
  // Each camera's last frame becomes a keyframe when tracked, not one already, and enough
  // of its view is new (tracking.requested_keyframe_min_new_view): without it, the surface
  // a camera first saw after its last keyframe was in no map, yet the final clouds are what
  // every evaluated frame is scored on and what the robot navigates by. A run stopped
  // early (stop_early) ends without it.
  bool final_keyframe = true;
  fusion::TableGeometryOptions table;
  // Which sides of each fused table the views saw end, and the table's size when known
  // (config section table:).
  fusion::TableSideOptions table_sides;
  recon::ReprojectionOptions reprojection;
  EvaluationOptions evaluation;
  bool sequential = false;  // cameras one after another, SLAM sequential: deterministic
  // Threaded, with each frame handed to tracking no earlier than its timestamp (from the
  // first frame of the rig), as a live camera would: stage times and frame latencies as
  // on the robot, not while the cameras' threads race through recorded frames.
  bool live = false;
  // Threaded: fuse the keyframes as they come, as live runs do (without their pacing),
  // instead of replaying the fusions after the cameras. The run then keeps only what
  // the fusions still take, where the replay keeps every keyframe's cloud and view
  // (1.2-1.7 MB each at 640x480: gigabytes over an hour of recording); the per-keyframe
  // tables take the poses tracking gave then, and keyframes that come while the fusion
  // is busy go unfused (the final fusion takes every camera's final cloud either way).
  bool fuse_during_run = false;
  // A threaded run of a recording longer than this (seconds, the longest camera's first
  // to last frame) fuses during the run as if fuse_during_run were set, so that hours of
  // recording fit in memory by default; 0: only when fuse_during_run says so.
  double fuse_during_run_beyond_s = 300.0;
  bool fuses_during_run() const { return live || fuse_during_run; }
  bool long_recording(double recording_s) const {
    return fuse_during_run_beyond_s > 0.0 && recording_s > fuse_during_run_beyond_s;
  }
  // ... of a recording spanning recording_s seconds.
  bool fuses_during_run(double recording_s) const {
    return fuses_during_run() || (!sequential && long_recording(recording_s));
  }
  // Threaded runs: the priority ("idle", the SCHED_IDLE policy, or a nice value 0..19)
  // of the threads that nothing waits on, so that each camera's keyframe worker
  // (segmentation, semantic map update, with the TBB workers its parallel steps wake)
  // has the cores when a keyframe comes: local mapping always, and tracking with its
  // frame reader when not live (they race ahead of the recorded frames' times there;
  // live, a frame's pose is as urgent as the map). The same work gets done, in another
  // order: on dynamic 981 and lowlight 982 (threaded, 2 runs each) nice 19 instead of 0
  // took the median keyframe update from 92-103 ms to 40-45 ms, pipeline_s 5.8-6.9 s
  // either way; live (dynamic 981) 49 instead of 62 ms, pose latency p95 28 against 31 ms
  // (lowering tracking there too: 33 ms, but p95 52 ms). Idle instead of nice 19: see
  // docs/how_it_works.md. 0: all threads alike.
  ThreadPriority background_priority{.idle = true};
  // Threaded runs: MiB of heap each camera's keyframe worker keeps resident, touched
  // when it starts and topped up after each keyframe while it waits for the next
  // (core/heap_reserve.h), so that a semantic-map update does not stall on page faults
  // for the memory it outgrows. 10 seeds, dynamic and lowlight, threaded: faults per
  // update ~350 -> ~1, median update 29.2 -> 26.9 ms, pipeline_s unchanged. 0: none.
  int keyframe_worker_heap_mb = 16;

  void validate() const;
};

// Fills options from a YAML file (see above); ConfigError naming the file on bad values.
PipelineOptions read_pipeline_options(const std::filesystem::path& file);
// The effective configuration, in the same layout (written next to the run's outputs).
YAML::Node pipeline_options_to_yaml(const PipelineOptions& options);

}  // namespace orslam::pipeline
