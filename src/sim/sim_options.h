#pragma once
// Options of `orslam simulate` (issue 3). Defaults in the struct, presets fill the
// preset-dependent ones, a YAML file may override any field by its name.
#include <cstdint>
#include <filesystem>
#include <string>

#include "geometry/camera.h"
#include "sim/sensor.h"

namespace orslam::sim {

struct SimOptions {
  std::string preset = "static";  // static | dynamic | lowlight | calibration
  int frames = -1;  // -1: preset default (300, 10 s at 30 Hz; calibration: 10, its captures are what it is for)
  std::uint64_t seed = 1;
  int width = 1280;
  int height = 720;
  int people = -1;  // -1: preset default (0 static/calibration, 3 dynamic/lowlight)
  double fps = 30.0;
  double start_time = 1000.0;         // timestamp of the BASE camera's first frame (s)
  double camera_time_offset = 0.0043; // OP camera frames this much after BASE frames (s)
  double hfov_deg = 75.0;             // horizontal field of view of every camera
  // Cameras per mount (1 or 2): a second BASE camera ("base2", higher on the column's
  // other side) and a second OP camera ("op2", on the platform's other edge, looking
  // farther ahead); each carries its own pose under ground_truth.cameras in rig.yaml.
  int base_cameras = 1;
  int op_cameras = 1;
  bool distortion = false;            // Azure Kinect-like radial/tangential distortion
  std::filesystem::path texture_dir = "../shared/data/textures";
  double dock_duration = 12.0;        // s, the base's approach to the table
  // Base motion of the non-calibration presets: "docking" (the approach above) or
  // "loop": the base stands beside the table and turns once around its vertical axis
  // (and 60 degrees more) over loop_duration seconds, so the cameras come back to their
  // first view (for loop closing).
  std::string motion = "docking";
  double loop_duration = 12.0;
  double lowlight_scale = 0.02;       // room light in the lowlight preset (surgical light stays on)
  SensorModel sensor;
  // Calibration preset.
  int calibration_captures = 20;
  int calibration_supersample = 2;    // per axis; anti-aliases edges (board squares have exact coverage)
  bool calibration_noise = true;      // sensor noise on capture images
  double square_size = 0.05;          // m
  int threads = 0;                    // frames rendered in parallel; 0 = all cores (output is identical)
  bool quiet = false;

  // Throws ConfigError on an unknown preset or an out-of-range value.
  void validate() const;
  int effective_frames() const;
  int effective_people() const;
  double light_scale() const;
  PinholeCamera camera() const;  // intrinsics of every camera
};

// Overrides fields from a YAML mapping of field names (sensor fields under `sensor:`);
// InputError naming the file, line and key on an unknown key or a value of the wrong
// type, naming the file and the key on a value out of its range.
void apply_options_yaml(SimOptions& options, const std::filesystem::path& path);
void write_options_yaml(const std::filesystem::path& path, const SimOptions& options);

}  // namespace orslam::sim
