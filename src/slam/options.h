#pragma once
// Options of the SLAM system (defaults from ORB-SLAM2's RGB-D settings where they
// exist). YAML fills them (keys = field names under the section names below).
#include <filesystem>
#include <string>

#include <yaml-cpp/yaml.h>

#include "core/thread_priority.h"
#include "io/yaml_section.h"
#include "features/orb_extractor.h"

namespace orslam::slam {

struct TrackingOptions {
  double bf = 40.0;                 // virtual stereo baseline x fx (px m), ORB-SLAM2 TUM value
  double close_depth_factor = 40.0; // close points: depth < factor * bf / fx (ORB-SLAM2 ThDepth)
  // Features with depth needed to initialize, at 640 x 480 (ORB-SLAM2: 500 of its 1000);
  // other sizes need the same share of their feature budget (orb.features_for): a fixed
  // 500 had kept a 320 x 240 camera (then given 250 features a frame) from ever initializing.
  int min_init_features_at_vga = 500;
  // Projection matching of the last frame's landmarks at the constant-velocity prediction
  // (ORB-SLAM's TrackWithMotionModel) as the first tracking step. Off by default: the pose
  // runs away some 35 frames after a keyframe, on tum_fr3_teddy_head (139 mm ATE) and on the
  // synthetic static preset as well (361 mm, no blur there), so the default tracks by
  // descriptor matching against the reference keyframe and uses the projection search only
  // when that fails (a fast turn away from the reference).
  bool motion_model_matching = false;
  double motion_radius = 15.0;      // projection window (px at level 0) for the motion model
  double local_radius = 3.0;        // window factor for the local map search
  int max_local_keyframes = 80;
  int min_inliers = 30;             // local map tracking success
  int min_inliers_after_relocalization = 50;
  int keyframe_max_frames = 30;     // a keyframe at least every this many frames (1 s at 30 Hz) if needed
  // A frame asked to become a keyframe (FrameInput::make_keyframe) becomes one when at
  // least this share of its depth pixels lies outside the latest keyframe's image
  // (new_view.h); a view the map holds already adds no surface, only one more vote of the
  // network's mistakes.
  double requested_keyframe_min_new_view = 0.03;
  double time_jump = 0.5;           // seconds between frames beyond which the motion model is dropped
  // A tracked pose this far from the constant-velocity prediction (per 1/30 s of frame
  // interval) is a wrong match set, not motion: with a person filling the view, matching
  // against the reference keyframe once converged 1.3 m and 40 deg away on 34 matches.
  // Real motion departs from the prediction by millimetres a frame (1 m/s^2 of
  // acceleration: 0.6 mm in 1/30 s). 0.15 m and 15 deg let 2-15 cm jumps through
  // (OP camera, dynamic seeds 7 and 344: ATE 3.0 and 7.3 mm; 1.8 and 2.9 mm with 3 cm
  // and 3 deg, 14 other seeds and TUM fr1 xyz / fr3 teddy unchanged).
  double max_prediction_error_m = 0.03;
  double max_prediction_error_deg = 3.0;
  // The fastest the camera moves (m/s; 0: no limit, as for a hand-held camera; see
  // robot_mounted_slam_options). A tracked or relocalized pose farther from the last
  // tracked one than this speed allows is refused.
  double max_speed = 0.0;
  // Wider images are scaled down to this width for tracking (0: full resolution); poses
  // stay metric. Tracking cost grows with the pixels and the features (more for larger
  // images, orb.features_at_vga): at 1280 x 720 it kept the pipeline slower than real time.
  int max_image_width = 0;
  std::string dynamic_mode = "crf+semantic";  // none | semantic | crf | crf+semantic (issue 7)

  void validate() const;
};

struct MappingOptions {
  int triangulation_neighbours = 10;
  int fuse_neighbours = 10;
  int ba_iterations_first = 5;
  int ba_iterations_second = 10;
  double keyframe_redundancy = 0.9;  // keyframe culling: fraction of landmarks seen elsewhere
  int max_new_depth_landmarks = 100;   // new close landmarks per keyframe (beyond the depth threshold)
  // Ours: the most a local BA may move a keyframe. A keyframe made while a person fills
  // the view is tied to the map by few landmarks, seen from nearly the same viewpoint
  // by the keyframe before it: along its viewing direction the BA then slides it, with
  // its new landmarks, by centimetres (OP camera, dynamic seed 344: 155 mm, pulled by
  // 14 landmarks on the person that the network missed). On TUM fr1 xyz / fr3 teddy and
  // 8 synthetic seeds, local BA moved keyframes by at most 17 mm and 0.9 deg.
  double max_ba_shift_m = 0.03;
  double max_ba_shift_deg = 3.0;
  // Sequential runs map each keyframe at once, so tracking would find local mapping idle
  // at every frame and make a keyframe wherever a quarter of the reference's matches are
  // lost: on fr3 teddy 87 keyframes and 31 s, against 32 and 2.9 s threaded (a keyframe
  // every 6 frames there, while the mapping thread works on the last). Sequential runs
  // therefore count mapping as busy for this many frames after a keyframe (5: 38
  // keyframes, 6.0 s, ATE 5.1 mm); 0: idle at every frame.
  int sequential_busy_frames = 5;
  // Priority of the local-mapping thread (threaded SLAM), "idle" or a nice value: local
  // BA refines the map behind tracking, so work that someone waits for may go first.
  ThreadPriority thread_priority;

  void validate() const;
};

struct LoopOptions {
  bool enabled = true;
  std::filesystem::path vocabulary;  // empty: data/orb_vocabulary.bin beside the binary's source, if present
  int min_keyframes = 10;            // no loop detection before this many keyframes
  int min_inliers = 40;
  // A candidate must be confirmed by this many consecutive keyframes whose candidates
  // fall into connected groups (ORB-SLAM's covisibility consistency threshold).
  int consistency = 3;
  bool global_ba = true;

  void validate() const;
};

struct SlamOptions {
  features::OrbOptions orb;
  TrackingOptions tracking;
  MappingOptions mapping;
  LoopOptions loop;
  bool sequential = false;

  void validate() const;
  // tracking.min_init_features_at_vga for images of this size (the tracked size).
  int min_init_features(int width, int height) const;
};

// For cameras that ride on a robot (`orslam run`, `orslam slam --rig`): its links move
// at most tracking.max_speed = 0.75 m/s (the simulated docking robot: 0.18 m/s). A
// faster pose is a wrong match set: in a threaded run of dynamic seed 772 the OP camera
// followed landmarks on a person who filled its view at about 1 m/s for five frames,
// each step within the prediction bound of the last (OP ATE 22.8 mm; 2.0-2.5 mm in 6
// runs with the limit). Their images are tracked at most 640 pixels wide
// (tracking.max_image_width), so that a 1280 x 720 rig runs in real time as well.
SlamOptions robot_mounted_slam_options();

// The file's fields over `defaults`. Unknown keys in orb, tracking, mapping and loop are
// errors; other top-level keys are left to `orslam run`'s reader (one file serves both).
SlamOptions read_slam_options(const std::filesystem::path& yaml_file, const SlamOptions& defaults = {});
// The same from a config file's top level, whose keys it marks as read.
SlamOptions read_slam_options(YamlSection& root, const SlamOptions& defaults);
YAML::Node slam_options_to_yaml(const SlamOptions& options);

}  // namespace orslam::slam
