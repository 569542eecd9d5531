#include "pipeline/calibration_choice.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "geometry/se3.h"

namespace orslam::pipeline {
namespace {

// The first source that holds a pose: the file, the rig.yaml, the ground truth (when
// `needed`, with a warning). report gets its source and its error against the truth.
std::optional<Pose> choose_pose(const std::optional<Pose>& in_file, const std::filesystem::path& file,
                                const std::optional<Pose>& in_rig, const std::optional<Pose>& in_truth, bool needed,
                                const std::string& label, RunLog& log, nlohmann::json& report) {
  std::optional<Pose> chosen;
  std::string source;
  if (in_file) {
    chosen = in_file, source = file.string();
  } else if (in_rig) {
    chosen = in_rig, source = "rig.yaml";
  } else if (needed && in_truth) {
    log.warn(fmt::format("rig.yaml has no calibration {}: fusing with the ground-truth one", label));
    chosen = in_truth, source = "ground truth";
  }
  if (!chosen) return chosen;
  report = {{"source", source}};
  if (in_truth && source != "ground truth") {  // as orslam calibrate reports it
    report["error_mm"] = (chosen->translation() - in_truth->translation()).norm() * 1000.0;
    report["error_deg"] = rotation_angle(in_truth->rotation().transpose() * chosen->rotation()) * 180.0 / M_PI;
  }
  return chosen;
}

std::optional<Pose> entry(const std::optional<RigExtrinsics>& e, const std::string& name) {
  if (!e) return std::nullopt;
  const auto it = e->cam_from_mount.find(name);
  return it == e->cam_from_mount.end() ? std::nullopt : std::optional(it->second);
}

}  // namespace

RigExtrinsics choose_calibration(const RigConfig& config, const std::filesystem::path& file, RunLog& log,
                                 nlohmann::json& report) {
  std::optional<RigExtrinsics> from_file;
  if (!file.empty()) {
    RigCalibrationFile read = read_rig_calibration(file);
    check_camera_names(read.poses, config.cameras, file, "calibration");
    // A copy of a rig.yaml (orslam calibrate --out) says which cameras it calibrated.
    if (!read.cameras.empty()) check_same_cameras(config.cameras, read.cameras, file);
    from_file = std::move(read.poses);
  }
  const std::optional<RigExtrinsics> truth =
      config.ground_truth ? std::optional<RigExtrinsics>(*config.ground_truth) : std::nullopt;
  RigExtrinsics c;
  // A camera's own pose first: it decides whether X and Y still have a camera to place.
  for (const RigCamera& camera : config.cameras) {
    const std::optional<Pose> own = entry(from_file, camera.name), in_rig = entry(config.calibration, camera.name);
    const std::optional<Pose> in_truth = entry(truth, camera.name);
    if (!own && !in_rig && !in_truth) continue;
    if (const auto pose = choose_pose(own, file, in_rig, in_truth, true, fmt::format("for camera '{}'", camera.name), log,
                                      report["cameras"][camera.name])) {
      c.cam_from_mount[camera.name] = *pose;
    }
  }
  const auto shared = [&](Mount mount, std::optional<Pose> RigExtrinsics::*pose, const char* label, const char* key) {
    // X or Y places the first camera on its mount, unless it has a pose of its own.
    const auto first = std::find_if(config.cameras.begin(), config.cameras.end(),
                                    [&](const RigCamera& cam) { return cam.mount == mount; });
    const bool needed = first != config.cameras.end() && !c.cam_from_mount.contains(first->name);
    c.*pose = choose_pose(from_file ? (*from_file).*pose : std::nullopt, file, config.calibration.*pose,
                          truth ? (*truth).*pose : std::nullopt, needed, label, log, report[key]);
    if (!(c.*pose)) report.erase(key);
  };
  shared(Mount::op, &RigExtrinsics::X_cam_op_from_op, "X (cam_op_from_op)", "X_cam_op_from_op");
  shared(Mount::base, &RigExtrinsics::Y_cam_base_from_base, "Y (cam_base_from_base)", "Y_cam_base_from_base");
  for (const RigCamera& camera : config.cameras) {
    std::string why;
    if (camera_on_mount(c, config.cameras, camera, &why)) continue;
    log.warn(fmt::format("camera '{}' takes no part in the fusion: {} (--calibrate CAPTURES_DIR, or a --calibration FILE "
                         "from orslam calibrate)",
                         camera.name, why));
  }
  return c;
}

}  // namespace orslam::pipeline
