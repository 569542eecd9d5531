#include "pipeline/calibration_choice.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "geometry/se3.h"

namespace orslam::pipeline {

RigExtrinsics choose_calibration(const RigConfig& config, const std::filesystem::path& file, RunLog& log,
                                 nlohmann::json& report) {
  const std::optional<RigExtrinsics> from_file = file.empty() ? std::nullopt : std::optional(read_rig_calibration(file));
  const std::optional<RigGroundTruth>& truth = config.ground_truth;
  const auto choose = [&](const char* name, const char* what, Mount mount, std::optional<Pose> RigExtrinsics::*pose) {
    const bool used = std::any_of(config.cameras.begin(), config.cameras.end(),
                                  [mount](const RigCamera& cam) { return cam.mount == mount; });
    std::optional<Pose> chosen;
    std::string source;
    if (from_file && (*from_file).*pose) {
      chosen = (*from_file).*pose, source = file.string();
    } else if (config.calibration.*pose) {
      chosen = config.calibration.*pose, source = "rig.yaml";
    } else if (used && truth && (*truth).*pose) {
      log.warn(fmt::format("rig.yaml has no calibration {} ({}): fusing with the ground-truth {}", name, what, name));
      chosen = (*truth).*pose, source = "ground truth";
    }
    if (!chosen) {
      if (used) {
        log.warn(fmt::format("no calibration {} ({}): its cameras take no part in the fusion (orslam calibrate, then "
                             "--calibration FILE)", name, what));
      }
      return chosen;
    }
    nlohmann::json& r = report[std::string(name) + "_" + what] = {{"source", source}};
    if (truth && (*truth).*pose && source != "ground truth") {  // as orslam calibrate reports it
      const Pose& t = *((*truth).*pose);
      r["error_mm"] = (chosen->translation() - t.translation()).norm() * 1000.0;
      r["error_deg"] = rotation_angle(t.rotation().transpose() * chosen->rotation()) * 180.0 / M_PI;
    }
    return chosen;
  };
  RigExtrinsics c;
  c.X_cam_op_from_op = choose("X", "cam_op_from_op", Mount::op, &RigExtrinsics::X_cam_op_from_op);
  c.Y_cam_base_from_base = choose("Y", "cam_base_from_base", Mount::base, &RigExtrinsics::Y_cam_base_from_base);
  return c;
}

}  // namespace orslam::pipeline
