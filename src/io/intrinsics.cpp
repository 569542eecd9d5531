#include "io/intrinsics.h"

#include <fmt/format.h>

#include "core/error.h"
#include "io/yaml_section.h"
#include "io/yaml_util.h"

namespace orslam {

CameraIntrinsics tum_intrinsics_preset(const std::string& name) {
  CameraIntrinsics in;
  in.depth_scale = 5000.0;
  in.camera.width = 640;
  in.camera.height = 480;
  PinholeCamera& c = in.camera;
  if (name == "fr1") {
    c.fx = 517.3, c.fy = 516.5, c.cx = 318.6, c.cy = 255.3;
    c.distortion = {0.2624, -0.9531, -0.0054, 0.0026, 1.1633};
  } else if (name == "fr2") {
    c.fx = 520.9, c.fy = 521.0, c.cx = 325.1, c.cy = 249.7;
    c.distortion = {0.2312, -0.7849, -0.0033, -0.0001, 0.9172};
  } else if (name == "fr3") {
    c.fx = 535.4, c.fy = 539.2, c.cx = 320.1, c.cy = 247.6;  // images already undistorted
  } else {
    throw ConfigError(fmt::format("unknown intrinsics preset '{}' (use fr1, fr2, fr3 or a YAML file)", name));
  }
  return in;
}

CameraIntrinsics read_intrinsics(YamlSection& section) {
  CameraIntrinsics in;
  PinholeCamera& c = in.camera;
  section.read_required("width", c.width);
  section.read_required("height", c.height);
  section.read_required("fx", c.fx);
  section.read_required("fy", c.fy);
  section.read_required("cx", c.cx);
  section.read_required("cy", c.cy);
  if (const YAML::Node d = section.take("distortion")) {
    try {
      c.distortion = d.as<std::vector<double>>();
    } catch (const YAML::Exception&) {
      throw section.error_at("distortion", fmt::format("'{}distortion' must be a list of numbers", section.where()));
    }
  }
  section.read("depth_scale", in.depth_scale);
  if (!(in.depth_scale > 0.0)) {
    throw section.error_at("depth_scale", fmt::format("'{}depth_scale' = {} must be positive", section.where(), in.depth_scale));
  }
  try {
    c.validate();
  } catch (const ConfigError& e) {
    throw section.error_at("width", e.what());
  }
  return in;
}

CameraIntrinsics read_intrinsics_yaml(const std::filesystem::path& path) {
  YamlSection root(load_yaml_file(path), path);
  const CameraIntrinsics in = read_intrinsics(root);
  root.reject_unknown_keys();
  return in;
}

void write_intrinsics_yaml(const std::filesystem::path& path, const CameraIntrinsics& in) {
  YAML::Node root;
  root["width"] = in.camera.width;
  root["height"] = in.camera.height;
  root["fx"] = yaml_number(in.camera.fx);
  root["fy"] = yaml_number(in.camera.fy);
  root["cx"] = yaml_number(in.camera.cx);
  root["cy"] = yaml_number(in.camera.cy);
  root["distortion"] = yaml_number_list(in.camera.distortion);
  root["depth_scale"] = yaml_number(in.depth_scale);
  save_yaml_file(path, root);
}

CameraIntrinsics intrinsics_from_argument(const std::string& preset_or_file) {
  if (preset_or_file == "fr1" || preset_or_file == "fr2" || preset_or_file == "fr3") {
    return tum_intrinsics_preset(preset_or_file);
  }
  return read_intrinsics_yaml(preset_or_file);
}

}  // namespace orslam
