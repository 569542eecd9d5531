#include "slam/options.h"

#include <cmath>

#include <fmt/format.h>

#include "core/error.h"
#include "dynamic/dynamic_labelling.h"
#include "io/yaml_util.h"

namespace orslam::slam {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw ConfigError("slam options: " + what);
}

template <typename T>
void read_field(const YAML::Node& section, const char* key, T& value, const std::filesystem::path& path) {
  if (!section || !section[key]) return;
  try {
    value = section[key].as<T>();
  } catch (const YAML::Exception& e) {
    throw InputError(path, static_cast<std::size_t>(section[key].Mark().line + 1), fmt::format("bad value for '{}'", key));
  }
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

SlamOptions read_slam_options(const std::filesystem::path& path, const SlamOptions& defaults) {
  const YAML::Node root = load_yaml_file(path);
  SlamOptions o = defaults;
  const YAML::Node orb = root["orb"], tracking = root["tracking"], mapping = root["mapping"], loop = root["loop"];
  read_field(orb, "features_at_vga", o.orb.features_at_vga, path);
  read_field(orb, "levels", o.orb.levels, path);
  read_field(orb, "scale_factor", o.orb.scale_factor, path);
  read_field(orb, "fast_threshold", o.orb.fast_threshold, path);
  read_field(orb, "min_fast_threshold", o.orb.min_fast_threshold, path);
  read_field(orb, "cell_size", o.orb.cell_size, path);
  read_field(tracking, "bf", o.tracking.bf, path);
  read_field(tracking, "close_depth_factor", o.tracking.close_depth_factor, path);
  read_field(tracking, "min_init_features_at_vga", o.tracking.min_init_features_at_vga, path);
  read_field(tracking, "motion_model_matching", o.tracking.motion_model_matching, path);
  read_field(tracking, "motion_radius", o.tracking.motion_radius, path);
  read_field(tracking, "local_radius", o.tracking.local_radius, path);
  read_field(tracking, "max_local_keyframes", o.tracking.max_local_keyframes, path);
  read_field(tracking, "min_inliers", o.tracking.min_inliers, path);
  read_field(tracking, "min_inliers_after_relocalization", o.tracking.min_inliers_after_relocalization, path);
  read_field(tracking, "keyframe_max_frames", o.tracking.keyframe_max_frames, path);
  read_field(tracking, "time_jump", o.tracking.time_jump, path);
  read_field(tracking, "max_prediction_error_m", o.tracking.max_prediction_error_m, path);
  read_field(tracking, "max_prediction_error_deg", o.tracking.max_prediction_error_deg, path);
  read_field(tracking, "max_speed", o.tracking.max_speed, path);
  read_field(tracking, "max_image_width", o.tracking.max_image_width, path);
  read_field(tracking, "dynamic_mode", o.tracking.dynamic_mode, path);
  read_field(mapping, "triangulation_neighbours", o.mapping.triangulation_neighbours, path);
  read_field(mapping, "fuse_neighbours", o.mapping.fuse_neighbours, path);
  read_field(mapping, "ba_iterations_first", o.mapping.ba_iterations_first, path);
  read_field(mapping, "ba_iterations_second", o.mapping.ba_iterations_second, path);
  read_field(mapping, "keyframe_redundancy", o.mapping.keyframe_redundancy, path);
  read_field(mapping, "max_new_depth_landmarks", o.mapping.max_new_depth_landmarks, path);
  read_field(mapping, "max_ba_shift_m", o.mapping.max_ba_shift_m, path);
  read_field(mapping, "max_ba_shift_deg", o.mapping.max_ba_shift_deg, path);
  if (mapping && mapping["thread_nice"]) {
    throw InputError(path, static_cast<std::size_t>(mapping["thread_nice"].Mark().line + 1),
                     "mapping.thread_nice is now mapping.thread_priority: idle or a nice value 0..19");
  }
  yaml_thread_priority(mapping, "thread_priority", o.mapping.thread_priority, path, "mapping.");
  read_field(loop, "enabled", o.loop.enabled, path);
  std::string vocabulary;
  read_field(loop, "vocabulary", vocabulary, path);
  if (!vocabulary.empty()) o.loop.vocabulary = vocabulary;
  read_field(loop, "min_keyframes", o.loop.min_keyframes, path);
  read_field(loop, "min_inliers", o.loop.min_inliers, path);
  read_field(loop, "consistency", o.loop.consistency, path);
  read_field(loop, "global_ba", o.loop.global_ba, path);
  read_field(root, "sequential", o.sequential, path);
  o.validate();
  return o;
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
