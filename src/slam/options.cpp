#include "slam/options.h"

#include <cmath>

#include <fmt/format.h>

#include "core/error.h"
#include "dynamic/dynamic_labelling.h"
#include "io/yaml_section.h"
#include "io/yaml_util.h"

namespace orslam::slam {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw ConfigError("slam options: " + what);
}

// Field tables of the SLAM sections, shared by the reader and the writer (the thread
// priority and the vocabulary path, texts, are read and written apart).
template <typename Visitor>
void visit_orb(features::OrbOptions& o, Visitor&& v) {
  v("features_at_vga", o.features_at_vga);
  v("levels", o.levels);
  v("scale_factor", o.scale_factor);
  v("fast_threshold", o.fast_threshold);
  v("min_fast_threshold", o.min_fast_threshold);
  v("cell_size", o.cell_size);
}

template <typename Visitor>
void visit_tracking(TrackingOptions& o, Visitor&& v) {
  v("bf", o.bf);
  v("close_depth_factor", o.close_depth_factor);
  v("min_init_features_at_vga", o.min_init_features_at_vga);
  v("motion_model_matching", o.motion_model_matching);
  v("motion_radius", o.motion_radius);
  v("local_radius", o.local_radius);
  v("max_local_keyframes", o.max_local_keyframes);
  v("min_inliers", o.min_inliers);
  v("min_inliers_after_relocalization", o.min_inliers_after_relocalization);
  v("keyframe_max_frames", o.keyframe_max_frames);
  v("requested_keyframe_min_new_view", o.requested_keyframe_min_new_view);
  v("time_jump", o.time_jump);
  v("max_prediction_error_m", o.max_prediction_error_m);
  v("max_prediction_error_deg", o.max_prediction_error_deg);
  v("max_speed", o.max_speed);
  v("max_image_width", o.max_image_width);
  v("dynamic_mode", o.dynamic_mode);
}

template <typename Visitor>
void visit_mapping(MappingOptions& o, Visitor&& v) {
  v("triangulation_neighbours", o.triangulation_neighbours);
  v("fuse_neighbours", o.fuse_neighbours);
  v("ba_iterations_first", o.ba_iterations_first);
  v("ba_iterations_second", o.ba_iterations_second);
  v("keyframe_redundancy", o.keyframe_redundancy);
  v("max_new_depth_landmarks", o.max_new_depth_landmarks);
  v("max_ba_shift_m", o.max_ba_shift_m);
  v("max_ba_shift_deg", o.max_ba_shift_deg);
  v("sequential_busy_frames", o.sequential_busy_frames);
}

template <typename Visitor>
void visit_loop(LoopOptions& o, Visitor&& v) {
  v("enabled", o.enabled);
  v("min_keyframes", o.min_keyframes);
  v("min_inliers", o.min_inliers);
  v("consistency", o.consistency);
  v("global_ba", o.global_ba);
}

}  // namespace

int SlamOptions::min_init_features(int width, int height) const {
  const double share = static_cast<double>(tracking.min_init_features_at_vga) / orb.features_at_vga;
  return static_cast<int>(std::lround(share * orb.features_for(width, height)));
}

void TrackingOptions::validate() const {
  require(bf > 0, "tracking.bf must be > 0");
  require(close_depth_factor > 0, "tracking.close_depth_factor must be > 0");
  require(min_init_features_at_vga >= 50, "tracking.min_init_features_at_vga must be >= 50");
  require(motion_radius > 0 && local_radius > 0, "tracking radii must be > 0");
  require(max_local_keyframes >= 5, "tracking.max_local_keyframes must be >= 5");
  require(min_inliers >= 10, "tracking.min_inliers must be >= 10");
  require(min_inliers_after_relocalization >= min_inliers, "tracking.min_inliers_after_relocalization < min_inliers");
  require(keyframe_max_frames >= 1, "tracking.keyframe_max_frames must be >= 1");
  require(requested_keyframe_min_new_view >= 0.0 && requested_keyframe_min_new_view <= 1.0,
          "tracking.requested_keyframe_min_new_view must lie in [0, 1]");
  require(time_jump > 0, "tracking.time_jump must be > 0");
  require(max_prediction_error_m > 0 && max_prediction_error_deg > 0, "tracking.max_prediction_error_* must be > 0");
  require(max_speed >= 0, "tracking.max_speed must be >= 0");
  require(max_image_width == 0 || max_image_width >= 160, "tracking.max_image_width must be 0 or >= 160");
  dynamic::parse_dynamic_mode(dynamic_mode);  // throws ConfigError for an unknown mode
}

void MappingOptions::validate() const {
  require(triangulation_neighbours >= 1 && fuse_neighbours >= 1, "mapping neighbour counts must be >= 1");
  require(ba_iterations_first >= 1 && ba_iterations_second >= 0, "mapping BA iterations");
  require(keyframe_redundancy > 0 && keyframe_redundancy <= 1, "mapping.keyframe_redundancy must be in (0, 1]");
  require(max_new_depth_landmarks >= 0, "mapping.max_new_depth_landmarks must be >= 0");
  require(max_ba_shift_m > 0 && max_ba_shift_deg > 0, "mapping.max_ba_shift_* must be > 0");
  require(sequential_busy_frames >= 0, "mapping.sequential_busy_frames must be >= 0");
  thread_priority.validate("slam options: mapping.thread_priority");
}

void LoopOptions::validate() const {
  require(min_keyframes >= 3, "loop.min_keyframes must be >= 3");
  require(min_inliers >= 20, "loop.min_inliers must be >= 20");
  require(consistency >= 0, "loop.consistency must be >= 0");
}

void SlamOptions::validate() const {
  orb.validate();
  tracking.validate();
  mapping.validate();
  loop.validate();
}

SlamOptions robot_mounted_slam_options() {
  SlamOptions o;
  o.tracking.max_speed = 0.75;
  o.tracking.max_image_width = 640;
  return o;
}

SlamOptions read_slam_options(YamlSection& root, const SlamOptions& defaults) {
  SlamOptions o = defaults;
  YamlSection orb = root.section("orb"), tracking = root.section("tracking"), mapping = root.section("mapping"),
              loop = root.section("loop");
  visit_orb(o.orb, yaml_reader(orb));
  visit_tracking(o.tracking, yaml_reader(tracking));
  visit_mapping(o.mapping, yaml_reader(mapping));
  if (mapping.has("thread_nice")) {
    throw mapping.error_at("thread_nice",
                           "mapping.thread_nice is now mapping.thread_priority: idle or a nice value 0..19");
  }
  read_thread_priority(mapping, "thread_priority", o.mapping.thread_priority);
  visit_loop(o.loop, yaml_reader(loop));
  std::string vocabulary;
  loop.read("vocabulary", vocabulary);
  if (!vocabulary.empty()) o.loop.vocabulary = vocabulary;
  root.read("sequential", o.sequential);
  for (const YamlSection* section : {&orb, &tracking, &mapping, &loop}) section->reject_unknown_keys();
  try {
    o.validate();
  } catch (const ConfigError& e) {
    throw ConfigError(root.path().string() + ": " + e.what());
  }
  return o;
}

SlamOptions read_slam_options(const std::filesystem::path& path, const SlamOptions& defaults) {
  YamlSection root(load_yaml_file(path), path);
  return read_slam_options(root, defaults);  // other top-level keys may belong to `orslam run` (one file for both)
}

YAML::Node slam_options_to_yaml(const SlamOptions& options) {
  SlamOptions o = options;  // the field tables take mutable fields
  YAML::Node root, orb, tracking, mapping, loop;
  visit_orb(o.orb, yaml_writer(orb));
  visit_tracking(o.tracking, yaml_writer(tracking));
  visit_mapping(o.mapping, yaml_writer(mapping));
  mapping["thread_priority"] = o.mapping.thread_priority.to_string();
  visit_loop(o.loop, yaml_writer(loop));
  loop["vocabulary"] = o.loop.vocabulary.string();
  root["orb"] = orb;
  root["tracking"] = tracking;
  root["mapping"] = mapping;
  root["loop"] = loop;
  root["sequential"] = o.sequential;
  return root;
}

}  // namespace orslam::slam
