#pragma once
// Camera intrinsics of a depth camera: pinhole model plus the depth scale
// (depth PNG value / depth_scale = metres). YAML file:
//   width: 640
//   height: 480
//   fx: 535.4
//   fy: 539.2
//   cx: 320.1
//   cy: 247.6
//   distortion: [0, 0, 0, 0, 0]   # optional, OpenCV order
//   depth_scale: 5000             # optional, default 1000
#include <filesystem>
#include <string>

#include "geometry/camera.h"

namespace orslam {

struct CameraIntrinsics {
  PinholeCamera camera;
  double depth_scale = 1000.0;
};

// Presets "fr1", "fr2", "fr3": the TUM RGB-D benchmark's published calibration
// (640x480, depth factor 5000). Throws ConfigError for an unknown name.
CameraIntrinsics tum_intrinsics_preset(const std::string& name);

class YamlSection;
// The keys above of one section (a file, or a camera of rig.yaml), validated; InputError
// naming the file, the line and the key (or what is wrong with the camera).
CameraIntrinsics read_intrinsics(YamlSection& section);
// A file of those keys and no others (a misspelt one is an error, not a default taken).
CameraIntrinsics read_intrinsics_yaml(const std::filesystem::path& path);
void write_intrinsics_yaml(const std::filesystem::path& path, const CameraIntrinsics& intrinsics);

// A preset name or else a YAML file path.
CameraIntrinsics intrinsics_from_argument(const std::string& preset_or_file);

}  // namespace orslam
