#include "pipeline/calibration_from_captures.h"

#include <fmt/format.h>

#include "calib/rig_calibration.h"
#include "io/rig.h"

namespace orslam::pipeline {
namespace {

// A capture without the camera's image is one where it did not see the board (the
// format stores no image then): counted in one line. Every other capture left out is a
// warning: an image that could not be used.
void warn_of_left_out(const std::vector<calib::DetectedCapture>& detections, const std::string& camera, RunLog& log) {
  std::size_t without_image = 0;
  for (const calib::DetectedCapture& d : detections) {
    if (d.no_image) {
      ++without_image;
    } else if (!d.rejected.empty()) {
      log.warn(fmt::format("calibration: {} capture {} left out: {}", camera, d.id, d.rejected));
    }
  }
  if (without_image > 0) {
    log.info(fmt::format("calibration: '{}' has no image of {} of the {} captures (it did not see the board there)", camera,
                         without_image, detections.size()));
  }
}

}  // namespace

std::filesystem::path calibrate_from_captures(const CalibrationCaptures& captures, const std::vector<RigCamera>& rig_cameras,
                                              const std::filesystem::path& out_dir, RunLog& log, nlohmann::json& report) {
  RigConfig config = read_rig_yaml(captures.dir / "rig.yaml");
  check_same_cameras(rig_cameras, config.cameras, captures.dir / "rig.yaml");
  calib::RigCalibrationOptions options;
  options.detection.board = calib::rig_board(config, captures.board, captures.square);
  log.info(fmt::format("calibrating the cameras to the robot from the captures in {} ({}x{} board, {:.4f} m squares)",
                       captures.dir.string(), options.detection.board.cols, options.detection.board.rows,
                       options.detection.board.square));
  const calib::RigCalibrationResult r = calib::calibrate_rig(captures.dir, config, options);
  warn_of_left_out(r.op_detections, r.op_camera, log);
  if (r.base_camera) warn_of_left_out(r.base_detections, *r.base_camera, log);
  for (const calib::MountCameraCalibration& c : r.others) warn_of_left_out(c.detections, c.camera, log);

  std::string placed = fmt::format("X from {} of {} captures ({:.3f} px through the kinematics)", r.hand_eye.used.size(),
                                   r.captures.size(), r.hand_eye.mean_chain_rms_px);
  if (r.Y) {
    placed += fmt::format(", Y from the {} captures '{}' saw too", r.y_capture_ids.size(), *r.base_camera);
  } else if (r.base_camera) {
    log.warn(fmt::format("calibration: '{}' saw the board in none of the captures '{}' used: no Y from the captures",
                         *r.base_camera, r.op_camera));
  }
  for (const calib::MountCameraCalibration& c : r.others) {
    if (c.cam_from_mount) {
      placed += fmt::format(", '{}' from {} captures", c.camera, c.capture_ids.size());
    } else {
      log.warn(fmt::format("calibration: '{}' saw the board in no capture: no pose for it from the captures", c.camera));
    }
  }
  config.calibration = calib::rig_extrinsics(r);
  const std::filesystem::path file = out_dir / "calibration.yaml";
  write_rig_yaml(file, config);
  log.info(fmt::format("calibrated: {} -> {}", placed, file.string()));
  report = {{"captures_dir", captures.dir.string()},
            {"file", file.string()},
            {"captures", r.captures.size()},
            {"hand_eye_captures", r.hand_eye.used.size()},
            {"hand_eye_mean_chain_rms_px", r.hand_eye.mean_chain_rms_px},
            {"y_captures", r.y_capture_ids.size()}};
  return file;
}

}  // namespace orslam::pipeline
