#include "io/rig.h"

#include <algorithm>
#include <cmath>
#include <type_traits>

#include <fmt/format.h>

#include "core/error.h"
#include "io/association.h"
#include "io/yaml_section.h"
#include "io/yaml_util.h"

namespace orslam {
namespace {

constexpr double kMaxAssociationDifference = 0.02;

std::optional<Pose> optional_pose(YamlSection& section, const std::string& key) {
  const YAML::Node node = section.take(key);
  if (!node) return std::nullopt;
  return yaml_pose(node, section.path(), section.where() + key);
}

void put_pose(YAML::Node& node, const std::string& key, const std::optional<Pose>& pose) {
  if (pose) node[key] = pose_to_yaml(*pose);
}

// X, Y and the per-camera `cameras:` poses of a calibration: or ground_truth: section.
void read_extrinsics(YamlSection& section, RigExtrinsics& e) {
  e.X_cam_op_from_op = optional_pose(section, "X_cam_op_from_op");
  e.Y_cam_base_from_base = optional_pose(section, "Y_cam_base_from_base");
  const YAML::Node cameras = section.take("cameras");
  if (!cameras) return;
  if (!cameras.IsMap()) {
    throw section.error_at("cameras", fmt::format("'{}cameras' must map camera names to cam_from_mount poses", section.where()));
  }
  for (const auto& kv : cameras) {
    const std::string name = kv.first.as<std::string>();
    e.cam_from_mount[name] = yaml_pose(kv.second, section.path(), section.where() + "cameras." + name);
  }
}

void write_extrinsics(YAML::Node& node, const RigExtrinsics& e) {
  put_pose(node, "X_cam_op_from_op", e.X_cam_op_from_op);
  put_pose(node, "Y_cam_base_from_base", e.Y_cam_base_from_base);
  for (const auto& [name, pose] : e.cam_from_mount) node["cameras"][name] = pose_to_yaml(pose);
}

RigCamera parse_camera(YamlSection n) {
  RigCamera cam;
  n.read_required("name", cam.name);
  cam.intrinsics = read_intrinsics(n);
  std::string mount = "base";
  n.read("mount", mount);
  if (mount != "base" && mount != "op") {
    throw n.error_at("mount", fmt::format("'{}mount' must be base or op, found '{}'", n.where(), mount));
  }
  cam.mount = mount == "op" ? Mount::op : Mount::base;
  n.reject_unknown_keys();
  return cam;
}

// Finds, for each frame, the file of `list` nearest in time (within 0.02 s).
void attach_nearest(std::vector<RgbdFrame>& frames, const std::vector<StampedFile>& list,
                    std::filesystem::path RgbdFrame::*member) {
  const std::vector<double> t = timestamps_of(list);
  for (RgbdFrame& f : frames) {
    const std::size_t i = closest_index(t, f.timestamp);
    if (i < t.size() && std::abs(t[i] - f.timestamp) < kMaxAssociationDifference) f.*member = list[i].path;
  }
}

}  // namespace

std::map<int, std::string> default_classes() {
  return {{kBackground, "background"},     {kOrTable, "or_table"},         {kHuman, "human"},
          {kCeilingLight, "ceiling_light"}, {kMayoStand, "mayo_stand"},     {kSterileTable, "sterile_table"},
          {kPatientSideCart, "patient_side_cart"}, {kOtherEquipment, "other_equipment"}};
}

const RigCamera& RigConfig::camera(const std::string& name) const {
  for (const RigCamera& c : cameras) {
    if (c.name == name) return c;
  }
  std::string names;
  for (const RigCamera& c : cameras) names += (names.empty() ? "" : ", ") + c.name;
  throw ConfigError(fmt::format("no camera named '{}' in the rig (cameras: {})", name, names));
}

int RigConfig::class_id(const std::string& name) const {
  for (const auto& [id, class_name] : classes) {
    if (class_name == name) return id;
  }
  throw ConfigError(fmt::format("no class named '{}' in the rig", name));
}

void check_camera_names(const RigExtrinsics& e, const std::vector<RigCamera>& cameras, const std::filesystem::path& path,
                        const std::string& where) {
  for (const auto& entry : e.cam_from_mount) {
    if (std::none_of(cameras.begin(), cameras.end(), [&](const RigCamera& c) { return c.name == entry.first; })) {
      throw InputError(path, fmt::format("'{}.cameras.{}': the rig has no camera named '{}'", where, entry.first, entry.first));
    }
  }
}

std::optional<Pose> camera_on_mount(const RigExtrinsics& extrinsics, const std::vector<RigCamera>& cameras,
                                    const RigCamera& camera, std::string* why) {
  if (const auto own = extrinsics.cam_from_mount.find(camera.name); own != extrinsics.cam_from_mount.end()) {
    return own->second;
  }
  const char* mount = camera.mount == Mount::op ? "op" : "base";
  const auto first = std::find_if(cameras.begin(), cameras.end(), [&](const RigCamera& c) { return c.mount == camera.mount; });
  if (first != cameras.end() && first->name != camera.name) {
    if (why) {
      *why = fmt::format("no pose of its own under calibration.cameras; {} places '{}', the first camera on mount {}",
                         camera.mount == Mount::op ? "X" : "Y", first->name, mount);
    }
    return std::nullopt;
  }
  const std::optional<Pose>& shared = extrinsics.of_mount(camera.mount);
  if (!shared && why) *why = camera.mount == Mount::op ? "no calibration X (cam_op_from_op)" : "no calibration Y (cam_base_from_base)";
  return shared;
}

void check_same_cameras(const std::vector<RigCamera>& rig, const std::vector<RigCamera>& theirs,
                        const std::filesystem::path& path) {
  const auto list = [](const std::vector<RigCamera>& cameras) {
    std::string text;
    for (const RigCamera& c : cameras) {
      text += fmt::format("{}{} on {}", text.empty() ? "" : ", ", c.name, c.mount == Mount::op ? "op" : "base");
    }
    return text;
  };
  const bool same = std::equal(rig.begin(), rig.end(), theirs.begin(), theirs.end(), [](const RigCamera& a, const RigCamera& b) {
    return a.name == b.name && a.mount == b.mount;
  });
  if (!same) {
    throw InputError(path, fmt::format("its cameras ({}) are not the rig's ({}): a calibration of another rig", list(theirs),
                                       list(rig)));
  }
}

namespace {

// rig.yaml is written by hand for recorded data: every key is checked, so that a misspelt
// one (`depth_scal: 5000`) is an error instead of a default silently taken.
RigConfig rig_config_from_yaml(const YAML::Node& yaml, const std::filesystem::path& path) {
  YamlSection root(yaml, path);
  RigConfig config;
  const YAML::Node cameras = root.take("cameras");
  if (!cameras || !cameras.IsSequence() || cameras.size() == 0) {
    throw InputError(path, "'cameras' must be a non-empty list");
  }
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    RigCamera cam = parse_camera(YamlSection(cameras[i], path, fmt::format("cameras[{}].", i)));
    for (const RigCamera& other : config.cameras) {
      if (other.name == cam.name) throw InputError(path, fmt::format("camera name '{}' appears twice", cam.name));
    }
    config.cameras.push_back(std::move(cam));
  }
  if (const YAML::Node classes = root.take("classes")) {
    config.classes.clear();
    try {
      for (const auto& kv : classes) config.classes[kv.first.as<int>()] = kv.second.as<std::string>();
    } catch (const YAML::Exception&) {
      throw root.error_at("classes", "'classes' must map integer ids to names");
    }
  }
  YamlSection calibration = root.section("calibration");
  read_extrinsics(calibration, config.calibration);
  calibration.reject_unknown_keys();
  if (root.has("ground_truth")) {
    YamlSection gt = root.section("ground_truth");
    RigGroundTruth g;
    read_extrinsics(gt, g);
    check_camera_names(g, config.cameras, path, "ground_truth");
    g.marker_from_base = optional_pose(gt, "marker_from_base");
    g.board_from_base = optional_pose(gt, "board_from_base");
    const auto read_optional = [&gt](const char* key, auto& value) {
      typename std::decay_t<decltype(value)>::value_type read_value{};
      if (gt.read(key, read_value)) value = read_value;
    };
    read_optional("square_size", g.square_size);
    read_optional("board_rows", g.board_rows);
    read_optional("board_cols", g.board_cols);
    gt.reject_unknown_keys();
    config.ground_truth = g;
  }
  root.reject_unknown_keys();
  check_camera_names(config.calibration, config.cameras, path, "calibration");
  return config;
}

}  // namespace

RigConfig read_rig_yaml(const std::filesystem::path& path) { return rig_config_from_yaml(load_yaml_file(path), path); }

RigCalibrationFile read_rig_calibration(const std::filesystem::path& path) {
  const YAML::Node yaml = load_yaml_file(path);
  RigCalibrationFile file;
  if (yaml["cameras"]) {  // a copy of a rig.yaml, checked as one
    RigConfig config = rig_config_from_yaml(yaml, path);
    file.poses = std::move(config.calibration);
    file.cameras = std::move(config.cameras);
  } else {
    YamlSection calibration(yaml["calibration"], path, "calibration.");
    read_extrinsics(calibration, file.poses);
    calibration.reject_unknown_keys();
  }
  if (file.poses.empty()) {
    throw InputError(path, "no 'calibration:' with X_cam_op_from_op, Y_cam_base_from_base or cameras (orslam calibrate "
                           "--out writes one)");
  }
  return file;
}

void write_rig_yaml(const std::filesystem::path& path, const RigConfig& config) {
  YAML::Node root;
  for (const RigCamera& cam : config.cameras) {
    YAML::Node n;
    const PinholeCamera& c = cam.intrinsics.camera;
    n["name"] = cam.name;
    n["width"] = c.width;
    n["height"] = c.height;
    n["fx"] = yaml_number(c.fx);
    n["fy"] = yaml_number(c.fy);
    n["cx"] = yaml_number(c.cx);
    n["cy"] = yaml_number(c.cy);
    n["distortion"] = yaml_number_list(c.distortion);
    n["depth_scale"] = yaml_number(cam.intrinsics.depth_scale);
    n["mount"] = cam.mount == Mount::op ? "op" : "base";
    root["cameras"].push_back(n);
  }
  YAML::Node classes(YAML::NodeType::Map);
  for (const auto& [id, name] : config.classes) classes[std::to_string(id)] = name;
  root["classes"] = classes;
  if (!config.calibration.empty()) {
    YAML::Node calibration;
    write_extrinsics(calibration, config.calibration);
    root["calibration"] = calibration;
  }
  if (config.ground_truth) {
    const RigGroundTruth& g = *config.ground_truth;
    YAML::Node gt;
    write_extrinsics(gt, g);
    put_pose(gt, "marker_from_base", g.marker_from_base);
    put_pose(gt, "board_from_base", g.board_from_base);
    if (g.square_size) gt["square_size"] = yaml_number(*g.square_size);
    if (g.board_rows) gt["board_rows"] = *g.board_rows;
    if (g.board_cols) gt["board_cols"] = *g.board_cols;
    root["ground_truth"] = gt;
  }
  save_yaml_file(path, root);
}

const RigCameraStream& RigSequence::stream(const std::string& camera_name) const {
  for (const RigCameraStream& s : streams) {
    if (s.camera.name == camera_name) return s;
  }
  config.camera(camera_name);  // throws with the list of names
  throw ConfigError(fmt::format("camera '{}' has no stream", camera_name));
}

void check_first_frame(const RigCameraStream& stream) {
  check_first_frames(stream.frames, stream.camera.intrinsics.camera, fmt::format("camera '{}' of rig.yaml", stream.camera.name));
}

std::filesystem::path rig_camera_dir(const std::filesystem::path& dir, const std::string& camera_name) {
  return dir / "cameras" / camera_name;
}

RigSequence open_rig_sequence(const std::filesystem::path& dir) {
  if (!std::filesystem::is_directory(dir)) throw InputError(dir, "rig sequence folder not found");
  RigSequence seq;
  seq.dir = dir;
  seq.config = read_rig_yaml(dir / "rig.yaml");
  if (std::filesystem::exists(dir / "kinematics.txt")) seq.kinematics = read_trajectory(dir / "kinematics.txt");
  if (std::filesystem::exists(dir / "base_groundtruth.txt")) {
    seq.base_ground_truth = read_trajectory(dir / "base_groundtruth.txt");
  }
  for (const RigCamera& cam : seq.config.cameras) {
    const auto cam_dir = rig_camera_dir(dir, cam.name);
    if (!std::filesystem::is_directory(cam_dir)) throw InputError(cam_dir, "camera folder not found");
    RigCameraStream stream;
    stream.camera = cam;
    // The frame lists are required: without rgb.txt a camera silently had no frames.
    if (!std::filesystem::exists(cam_dir / "rgb.txt")) throw InputError(cam_dir / "rgb.txt", "file not found");
    stream.frames = associate_rgb_depth(read_frame_list(cam_dir / "rgb.txt"), read_frame_list(cam_dir / "depth.txt"),
                                        kMaxAssociationDifference);
    if (std::filesystem::exists(cam_dir / "ir.txt")) {
      attach_nearest(stream.frames, read_frame_list(cam_dir / "ir.txt"), &RgbdFrame::ir);
    }
    if (std::filesystem::exists(cam_dir / "labels.txt")) {
      attach_nearest(stream.frames, read_frame_list(cam_dir / "labels.txt"), &RgbdFrame::labels);
    }
    if (std::filesystem::exists(cam_dir / "groundtruth.txt")) {
      stream.ground_truth = read_trajectory(cam_dir / "groundtruth.txt");
    }
    seq.streams.push_back(std::move(stream));
  }
  return seq;
}

}  // namespace orslam
