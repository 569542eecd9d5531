#include "sim/sim_options.h"

#include <cmath>
#include <fstream>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "core/error.h"
#include "io/yaml_section.h"
#include "io/yaml_util.h"

namespace orslam::sim {
namespace {

// Field table shared by the YAML reader and writer.
template <typename Visitor>
void visit_fields(SimOptions& o, Visitor&& v) {
  v("preset", o.preset);
  v("frames", o.frames);
  v("seed", o.seed);
  v("width", o.width);
  v("height", o.height);
  v("people", o.people);
  v("fps", o.fps);
  v("start_time", o.start_time);
  v("camera_time_offset", o.camera_time_offset);
  v("hfov_deg", o.hfov_deg);
  v("base_cameras", o.base_cameras);
  v("op_cameras", o.op_cameras);
  v("distortion", o.distortion);
  v("dock_duration", o.dock_duration);
  v("motion", o.motion);
  v("loop_duration", o.loop_duration);
  v("lowlight_scale", o.lowlight_scale);
  v("calibration_captures", o.calibration_captures);
  v("calibration_supersample", o.calibration_supersample);
  v("calibration_noise", o.calibration_noise);
  v("square_size", o.square_size);
  v("threads", o.threads);
  v("quiet", o.quiet);
}

template <typename Visitor>
void visit_sensor(SensorModel& s, Visitor&& v) {
  v("noise", s.noise);
  v("exposure", s.exposure);
  v("gain", s.gain);
  v("shot_noise", s.shot_noise);
  v("read_noise", s.read_noise);
  v("depth_sigma0", s.depth_sigma0);
  v("depth_sigma_k", s.depth_sigma_k);
  v("depth_min", s.depth_min);
  v("depth_max", s.depth_max);
  v("grazing_cos", s.grazing_cos);
  v("edge_jump", s.edge_jump);
  v("edge_hole_probability", s.edge_hole_probability);
  v("dropout", s.dropout);
  v("ir_gain", s.ir_gain);
  v("ir_shot", s.ir_shot);
  v("ir_read", s.ir_read);
}

}  // namespace

void SimOptions::validate() const {
  if (preset != "static" && preset != "dynamic" && preset != "lowlight" && preset != "calibration") {
    throw ConfigError(fmt::format("unknown preset '{}' (static, dynamic, lowlight, calibration)", preset));
  }
  if (frames < -1 || frames == 0) throw ConfigError("frames must be >= 1 (or -1 for the preset default)");
  if (width < 16 || height < 16 || width > 8192 || height > 8192) throw ConfigError("width/height must be in [16, 8192]");
  if (people < -1 || people > 64) throw ConfigError("people must be in [0, 64] (or -1 for the preset default)");
  if (!(fps > 0 && fps <= 1000)) throw ConfigError("fps must be in (0, 1000]");
  if (!(std::abs(camera_time_offset) < 0.5 / fps)) throw ConfigError("camera_time_offset must be below half a frame period");
  if (!(start_time >= 0 && start_time < 1e7)) throw ConfigError("start_time must be in [0, 1e7) s");
  if (!(hfov_deg >= 20 && hfov_deg <= 120)) throw ConfigError("hfov_deg must be in [20, 120]");
  if (base_cameras < 1 || base_cameras > 2 || op_cameras < 1 || op_cameras > 2) {
    throw ConfigError("base_cameras and op_cameras must be 1 or 2");
  }
  if (!(dock_duration > 0)) throw ConfigError("dock_duration must be > 0");
  if (motion != "docking" && motion != "loop") throw ConfigError(fmt::format("unknown motion '{}' (docking, loop)", motion));
  if (!(loop_duration > 0)) throw ConfigError("loop_duration must be > 0");
  if (!(lowlight_scale > 0 && lowlight_scale <= 1)) throw ConfigError("lowlight_scale must be in (0, 1]");
  if (calibration_captures < 15 || calibration_captures > 100) throw ConfigError("calibration_captures must be in [15, 100]");
  if (calibration_supersample < 1 || calibration_supersample > 8) throw ConfigError("calibration_supersample must be in [1, 8]");
  if (!(square_size >= 0.01 && square_size <= 0.1)) throw ConfigError("square_size must be in [0.01, 0.1] m");
  if (threads < 0 || threads > 256) throw ConfigError("threads must be in [0, 256]");
  sensor.validate();
}

int SimOptions::effective_frames() const {
  if (frames > 0) return frames;
  return preset == "calibration" ? 10 : 300;
}

int SimOptions::effective_people() const {
  if (people >= 0) return people;
  return preset == "dynamic" || preset == "lowlight" ? 3 : 0;
}

double SimOptions::light_scale() const { return preset == "lowlight" ? lowlight_scale : 1.0; }

PinholeCamera SimOptions::camera() const {
  // Azure Kinect-like: square pixels, principal point slightly off centre.
  PinholeCamera c;
  c.width = width;
  c.height = height;
  c.fx = 0.5 * width / std::tan(hfov_deg * M_PI / 360.0);
  c.fy = c.fx * 1.0008;
  c.cx = 0.5 * width - 0.5 + 0.0041 * width;
  c.cy = 0.5 * height - 0.5 - 0.0058 * height;
  if (distortion) c.distortion = {0.072, -0.046, 0.0007, -0.0004, 0.006};
  return c;
}

void apply_options_yaml(SimOptions& options, const std::filesystem::path& path) {
  YamlSection root(load_yaml_file(path), path);
  visit_fields(options, yaml_reader(root));
  std::string texture_dir;
  if (root.read("texture_dir", texture_dir)) options.texture_dir = texture_dir;
  YamlSection sensor = root.section("sensor");
  visit_sensor(options.sensor, yaml_reader(sensor));
  for (const YamlSection* section : {&root, &sensor}) section->reject_unknown_keys();
  try {
    options.validate();
  } catch (const ConfigError& e) {
    throw InputError(path, e.what());  // a value out of its range: name the file it came from
  }
}

void write_options_yaml(const std::filesystem::path& path, const SimOptions& options) {
  SimOptions copy = options;
  YAML::Node root, sensor;
  visit_fields(copy, yaml_writer(root));
  root["texture_dir"] = options.texture_dir.string();
  visit_sensor(copy.sensor, yaml_writer(sensor));
  root["sensor"] = sensor;
  save_yaml_file(path, root);
}

}  // namespace orslam::sim
