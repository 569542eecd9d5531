#pragma once
// Calibration of a rig sequence's cameras to the robot (the paper's Section II-A):
// X = cam_op_from_op by hand-eye from the OP camera's captures and T_kin = op_from_base,
// then Y = cam_base_from_base = K_i^-1 S_i X T_i from the captures where the BASE camera
// sees the board too. Inputs: <dir>/calibration/captures.txt and
// <dir>/calibration/<camera>/<capture_id>.png (DESIGN.md "Data formats").
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "calib/captures.h"
#include "calib/handeye_io.h"
#include "io/rig.h"

namespace orslam::calib {

struct RigCalibrationOptions {
  DetectionOptions detection;
  HandEyeOptions hand_eye;  // hand_eye.refine: joint reprojection refinement of X, Y and the board pose
  void validate() const;
};

// A camera beyond the first on its mount: its cam_from_mount from the board poses it saw,
// through the hand-eye's board_from_base Z (and T_kin for an OP camera).
struct MountCameraCalibration {
  std::string camera;
  Mount mount = Mount::base;
  std::optional<Pose> cam_from_mount;   // nullopt: it saw the board in no capture
  std::vector<DetectedCapture> detections;
  std::vector<std::string> capture_ids;  // the captures it saw the board in
  std::vector<double> chain_rms_px;      // its corners through cam_from_mount, Z and T_kin, per capture
  std::vector<PoseResidual> consistency; // each capture's sample against cam_from_mount
};

struct RigCalibrationResult {
  std::string op_camera;
  std::optional<std::string> base_camera;
  std::vector<RigCapture> captures;
  std::vector<DetectedCapture> op_detections;
  std::vector<DetectedCapture> base_detections;  // empty without a BASE camera
  HandEyeSolution hand_eye;                      // cam_from_hand = X, Z = board_from_base
  std::optional<Pose> Y;                         // cam_base_from_base
  std::vector<std::string> y_capture_ids;        // captures both cameras saw
  std::vector<double> base_chain_rms_px;         // BASE corners through Y Z^-1, per y capture
  std::vector<PoseResidual> y_consistency;       // K_i^-1 S_i X T_i against Y
  std::vector<MountCameraCalibration> others;    // every further camera, in rig order
};

// The poses a run places the cameras with (rig.yaml's `calibration:`): X, Y and the
// further cameras' cam_from_mount.
RigExtrinsics rig_extrinsics(const RigCalibrationResult& result);

// The board that rig.yaml's ground truth names (simulated captures), else 9x6 inner
// corners of 25 mm squares; square (metres, > 0) and cols_x_rows ("9x6", non-empty)
// override it where given.
BoardSpec rig_board(const RigConfig& config, const std::string& cols_x_rows = "", double square = 0.0);

// The OP camera is the first with mount op; the BASE camera the first with mount base (if any);
// they give X, Z and Y. Every further camera gets its own cam_from_mount (others).
// Throws ConfigError without an OP camera, DegenerateInputError for unusable captures.
RigCalibrationResult calibrate_rig(const std::filesystem::path& dir, const RigConfig& config,
                                   const RigCalibrationOptions& options);

}  // namespace orslam::calib
