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
  orb.read("features_at_vga", o.orb.features_at_vga);
  orb.read("levels", o.orb.levels);
  orb.read("scale_factor", o.orb.scale_factor);
  orb.read("fast_threshold", o.orb.fast_threshold);
  orb.read("min_fast_threshold", o.orb.min_fast_threshold);
  orb.read("cell_size", o.orb.cell_size);
  tracking.read("bf", o.tracking.bf);
  tracking.read("close_depth_factor", o.tracking.close_depth_factor);
  tracking.read("min_init_features_at_vga", o.tracking.min_init_features_at_vga);
  tracking.read("motion_model_matching", o.tracking.motion_model_matching);
  tracking.read("motion_radius", o.tracking.motion_radius);
  tracking.read("local_radius", o.tracking.local_radius);
  tracking.read("max_local_keyframes", o.tracking.max_local_keyframes);
  tracking.read("min_inliers", o.tracking.min_inliers);
  tracking.read("min_inliers_after_relocalization", o.tracking.min_inliers_after_relocalization);
  tracking.read("keyframe_max_frames", o.tracking.keyframe_max_frames);
  tracking.read("time_jump", o.tracking.time_jump);
  tracking.read("max_prediction_error_m", o.tracking.max_prediction_error_m);
  tracking.read("max_prediction_error_deg", o.tracking.max_prediction_error_deg);
  tracking.read("max_speed", o.tracking.max_speed);
  tracking.read("max_image_width", o.tracking.max_image_width);
  tracking.read("dynamic_mode", o.tracking.dynamic_mode);
  mapping.read("triangulation_neighbours", o.mapping.triangulation_neighbours);
  mapping.read("fuse_neighbours", o.mapping.fuse_neighbours);
  mapping.read("ba_iterations_first", o.mapping.ba_iterations_first);
  mapping.read("ba_iterations_second", o.mapping.ba_iterations_second);
  mapping.read("keyframe_redundancy", o.mapping.keyframe_redundancy);
  mapping.read("max_new_depth_landmarks", o.mapping.max_new_depth_landmarks);
  mapping.read("max_ba_shift_m", o.mapping.max_ba_shift_m);
  mapping.read("max_ba_shift_deg", o.mapping.max_ba_shift_deg);
  if (mapping.has("thread_nice")) {
    throw mapping.error_at("thread_nice",
                           "mapping.thread_nice is now mapping.thread_priority: idle or a nice value 0..19");
  }
  read_thread_priority(mapping, "thread_priority", o.mapping.thread_priority);
  loop.read("enabled", o.loop.enabled);
  std::string vocabulary;
  loop.read("vocabulary", vocabulary);
  if (!vocabulary.empty()) o.loop.vocabulary = vocabulary;
  loop.read("min_keyframes", o.loop.min_keyframes);
  loop.read("min_inliers", o.loop.min_inliers);
  loop.read("consistency", o.loop.consistency);
  loop.read("global_ba", o.loop.global_ba);
  root.read("sequential", o.sequential);
  for (const YamlSection* section : {&orb, &tracking, &mapping, &loop}) section->reject_unknown_keys();
  o.validate();
  return o;
}

SlamOptions read_slam_options(const std::filesystem::path& path, const SlamOptions& defaults) {
  YamlSection root(load_yaml_file(path), path);
  return read_slam_options(root, defaults);  // other top-level keys may belong to `orslam run` (one file for both)
}

YAML::Node slam_options_to_yaml(const SlamOptions& o) {
  YAML::Node root;
  root["orb"]["features_at_vga"] = o.orb.features_at_vga;
  root["orb"]["levels"] = o.orb.levels;
  root["orb"]["scale_factor"] = o.orb.scale_factor;
  root["orb"]["fast_threshold"] = o.orb.fast_threshold;
  root["orb"]["min_fast_threshold"] = o.orb.min_fast_threshold;
  root["orb"]["cell_size"] = o.orb.cell_size;
  root["tracking"]["bf"] = o.tracking.bf;
  root["tracking"]["close_depth_factor"] = o.tracking.close_depth_factor;
  root["tracking"]["min_init_features_at_vga"] = o.tracking.min_init_features_at_vga;
  root["tracking"]["motion_model_matching"] = o.tracking.motion_model_matching;
  root["tracking"]["motion_radius"] = o.tracking.motion_radius;
  root["tracking"]["local_radius"] = o.tracking.local_radius;
  root["tracking"]["max_local_keyframes"] = o.tracking.max_local_keyframes;
  root["tracking"]["min_inliers"] = o.tracking.min_inliers;
  root["tracking"]["min_inliers_after_relocalization"] = o.tracking.min_inliers_after_relocalization;
  root["tracking"]["keyframe_max_frames"] = o.tracking.keyframe_max_frames;
  root["tracking"]["time_jump"] = o.tracking.time_jump;
  root["tracking"]["max_prediction_error_m"] = o.tracking.max_prediction_error_m;
  root["tracking"]["max_prediction_error_deg"] = o.tracking.max_prediction_error_deg;
  root["tracking"]["max_speed"] = o.tracking.max_speed;
  root["tracking"]["max_image_width"] = o.tracking.max_image_width;
  root["tracking"]["dynamic_mode"] = o.tracking.dynamic_mode;
  root["mapping"]["triangulation_neighbours"] = o.mapping.triangulation_neighbours;
  root["mapping"]["fuse_neighbours"] = o.mapping.fuse_neighbours;
  root["mapping"]["ba_iterations_first"] = o.mapping.ba_iterations_first;
  root["mapping"]["ba_iterations_second"] = o.mapping.ba_iterations_second;
  root["mapping"]["keyframe_redundancy"] = o.mapping.keyframe_redundancy;
  root["mapping"]["max_new_depth_landmarks"] = o.mapping.max_new_depth_landmarks;
  root["mapping"]["max_ba_shift_m"] = o.mapping.max_ba_shift_m;
  root["mapping"]["max_ba_shift_deg"] = o.mapping.max_ba_shift_deg;
  root["mapping"]["thread_priority"] = o.mapping.thread_priority.to_string();
  root["loop"]["enabled"] = o.loop.enabled;
  root["loop"]["vocabulary"] = o.loop.vocabulary.string();
  root["loop"]["min_keyframes"] = o.loop.min_keyframes;
  root["loop"]["min_inliers"] = o.loop.min_inliers;
  root["loop"]["consistency"] = o.loop.consistency;
  root["loop"]["global_ba"] = o.loop.global_ba;
  root["sequential"] = o.sequential;
  return root;
}

}  // namespace orslam::slam
