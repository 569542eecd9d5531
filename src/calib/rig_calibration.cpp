#include "calib/rig_calibration.h"

#include <algorithm>
#include <map>

#include <fmt/format.h>

#include "core/error.h"

namespace orslam::calib {
namespace {

const RigCamera* first_with_mount(const RigConfig& config, Mount mount) {
  for (const RigCamera& c : config.cameras) {
    if (c.mount == mount) return &c;
  }
  return nullptr;
}

std::vector<DetectedCapture> detect_camera(const std::filesystem::path& dir, const RigCamera& camera,
                                           const std::vector<RigCapture>& captures, const DetectionOptions& options) {
  std::vector<std::string> ids;
  std::vector<std::filesystem::path> images;
  for (const RigCapture& c : captures) {
    ids.push_back(c.id);
    images.push_back(dir / "calibration" / camera.name / (c.id + ".png"));
  }
  return detect_captures(ids, images, camera.intrinsics.camera, options);
}

// cam_from_mount of a further camera: per capture where it saw the board,
// cam_from_board * Z (base) or cam_from_board * Z * T_kin^-1 (op), averaged on SE(3).
MountCameraCalibration calibrate_further_camera(const std::filesystem::path& dir, const RigCamera& camera,
                                                const std::vector<RigCapture>& captures, const Pose& board_from_base,
                                                const DetectionOptions& options) {
  MountCameraCalibration c;
  c.camera = camera.name;
  c.mount = camera.mount;
  c.detections = detect_camera(dir, camera, captures, options);
  const auto mount_from_base = [&](std::size_t i) {
    return camera.mount == Mount::op ? captures[i].op_from_base : Pose::Identity();
  };
  std::vector<Pose> samples;
  for (std::size_t i = 0; i < captures.size(); ++i) {
    if (!c.detections[i].board) continue;
    samples.push_back(c.detections[i].board->cam_from_board * board_from_base * mount_from_base(i).inverse());
    c.capture_ids.push_back(captures[i].id);
  }
  if (samples.empty()) return c;
  c.cam_from_mount = pose_mean(samples);
  for (std::size_t i = 0, k = 0; i < captures.size(); ++i) {
    if (!c.detections[i].board) continue;
    const Pose cam_from_board = *c.cam_from_mount * mount_from_base(i) * board_from_base.inverse();
    c.chain_rms_px.push_back(
        rms(reprojection_errors(c.detections[i].board->corners, options.board, camera.intrinsics.camera, cam_from_board)));
    c.consistency.push_back(pose_error(samples[k++], *c.cam_from_mount));
  }
  return c;
}

}  // namespace

RigExtrinsics rig_extrinsics(const RigCalibrationResult& result) {
  RigExtrinsics e;
  e.X_cam_op_from_op = result.hand_eye.cam_from_hand;
  e.Y_cam_base_from_base = result.Y;
  for (const MountCameraCalibration& c : result.others) {
    if (c.cam_from_mount) e.cam_from_mount[c.camera] = *c.cam_from_mount;
  }
  return e;
}

BoardSpec rig_board(const RigConfig& config, const std::string& cols_x_rows, double square) {
  BoardSpec board;
  if (const auto& gt = config.ground_truth) {
    if (gt->board_cols && gt->board_rows) board.cols = *gt->board_cols, board.rows = *gt->board_rows;
    if (gt->square_size) board.square = *gt->square_size;
  }
  if (square > 0.0) board.square = square;
  if (!cols_x_rows.empty()) board = parse_board_size(cols_x_rows, board.square);
  return board;
}

void RigCalibrationOptions::validate() const {
  detection.validate();
  hand_eye.validate();
}

RigCalibrationResult calibrate_rig(const std::filesystem::path& dir, const RigConfig& config,
                                   const RigCalibrationOptions& options) {
  options.validate();
  const RigCamera* op = first_with_mount(config, Mount::op);
  if (!op) throw ConfigError("the rig has no camera with mount: op, so there is no hand-eye X to calibrate");
  const RigCamera* base = first_with_mount(config, Mount::base);
  RigCalibrationResult result;
  result.op_camera = op->name;
  result.captures = read_rig_captures(dir / "calibration" / "captures.txt");
  std::vector<Pose> op_from_base;
  for (const RigCapture& c : result.captures) op_from_base.push_back(c.op_from_base);

  result.op_detections = detect_camera(dir, *op, result.captures, options.detection);
  HandEyeOptions hand_eye = options.hand_eye;
  hand_eye.refine = false;  // refined below jointly with Y
  try {
    result.hand_eye = solve_hand_eye_captures(result.op_detections, op_from_base, op->intrinsics.camera,
                                              options.detection.board, hand_eye);
  } catch (const DegenerateInputError& e) {
    // Too few usable captures: say why the others were left out (the most common reason).
    std::map<std::string, int> reasons;
    for (const DetectedCapture& d : result.op_detections) {
      if (!d.rejected.empty()) ++reasons[d.rejected];
    }
    if (reasons.empty()) throw;
    const auto most =
        std::max_element(reasons.begin(), reasons.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
    int left_out = 0;
    for (const auto& [reason, count] : reasons) left_out += count;
    throw DegenerateInputError(fmt::format("{} ('{}' left out {} of {} captures, {} of them: {})", e.what(), op->name, left_out,
                                           result.op_detections.size(), most->second, most->first));
  }
  const Pose& X = result.hand_eye.cam_from_hand;
  std::vector<std::vector<Eigen::Vector2d>> base_corners;  // of the captures Y is averaged over
  if (base) {
    result.base_camera = base->name;
    result.base_detections = detect_camera(dir, *base, result.captures, options.detection);
    // Y_i = K_i^-1 S_i X T_i over the captures both cameras saw, averaged on SE(3).
    std::vector<Pose> y_samples;
    for (std::size_t i = 0; i < result.captures.size(); ++i) {
      if (!result.op_detections[i].board || !result.base_detections[i].board) continue;
      const Pose S = result.op_detections[i].board->cam_from_board.inverse();
      y_samples.push_back(result.base_detections[i].board->cam_from_board * S * X * op_from_base[i]);
      base_corners.push_back(result.base_detections[i].board->corners);
      result.y_capture_ids.push_back(result.captures[i].id);
    }
    // No capture both cameras saw: X stands alone, without Y (the caller says so).
    if (!y_samples.empty()) result.Y = pose_mean(y_samples);
  }
  if (options.hand_eye.refine) {
    ReprojectionInput input;
    input.board = options.detection.board;
    input.hand_camera = op->intrinsics.camera;
    for (std::size_t i : result.hand_eye.used) {
      input.hand_corners.push_back(result.op_detections[i].board->corners);
      input.hand_from_base.push_back(op_from_base[i]);
    }
    if (result.Y) {
      input.static_camera = base->intrinsics.camera;
      input.static_corners = base_corners;
    }
    result.hand_eye.refinement = refine_reprojection(input, X, result.hand_eye.Z, result.Y, options.hand_eye.refinement);
    result.hand_eye.cam_from_hand = result.hand_eye.refinement->cam_from_hand;
    result.hand_eye.Z = result.hand_eye.refinement->board_from_base;
    if (result.Y) result.Y = result.hand_eye.refinement->static_cam_from_base;
  }
  update_residuals(result.hand_eye, result.op_detections, op_from_base, op->intrinsics.camera, options.detection.board);
  if (result.Y) {
    const Pose base_from_board = result.hand_eye.Z.inverse();
    for (std::size_t i = 0; i < result.captures.size(); ++i) {
      if (!result.op_detections[i].board || !result.base_detections[i].board) continue;
      const BoardPose& k = *result.base_detections[i].board;
      result.base_chain_rms_px.push_back(
          rms(reprojection_errors(k.corners, options.detection.board, base->intrinsics.camera, *result.Y * base_from_board)));
      const Pose S = result.op_detections[i].board->cam_from_board.inverse();
      result.y_consistency.push_back(
          pose_error(k.cam_from_board * S * result.hand_eye.cam_from_hand * op_from_base[i], *result.Y));
    }
  }
  for (const RigCamera& camera : config.cameras) {
    if (&camera == op || &camera == base) continue;
    result.others.push_back(calibrate_further_camera(dir, camera, result.captures, result.hand_eye.Z, options.detection));
  }
  return result;
}

}  // namespace orslam::calib
