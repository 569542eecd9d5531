#pragma once
// From checkerboard images and robot poses to a hand-eye solution: detection and PnP per
// capture (rejecting failed detections and high reprojection errors), the AX = XB
// solvers, and optionally the joint reprojection refinement (refine.h).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "calib/board.h"
#include "calib/handeye.h"
#include "calib/refine.h"

namespace orslam::calib {

struct DetectedCapture {
  std::string id;
  std::optional<BoardPose> board;  // cam_from_board by PnP; empty when rejected
  std::string rejected;            // why it was left out ("" when used)
  bool no_image = false;           // left out for want of an image: the camera did not see the board there
};

struct DetectionOptions {
  BoardSpec board;
  double max_rms_px = 1.0;  // PnP reprojection RMS above this leaves the capture out
  void validate() const;
};

// Reads each image (grayscale) and detects the board; unreadable images, failed detections
// and high reprojection errors are recorded in `rejected`, never thrown.
std::vector<DetectedCapture> detect_captures(const std::vector<std::string>& ids,
                                             const std::vector<std::filesystem::path>& images,
                                             const PinholeCamera& camera, const DetectionOptions& options);

struct HandEyeOptions {
  HandEyeMethod method = HandEyeMethod::andreff;
  bool compare_all = false;  // also solve with every other method
  bool refine = false;       // joint reprojection refinement of X and Z
  DegeneracyOptions degeneracy;
  RefineOptions refinement;
  void validate() const;
};

struct CaptureResidual {
  std::string id;
  double pnp_rms_px = 0.0;    // board pose of this capture alone
  double chain_rms_px = 0.0;  // through the calibrated chain X T_i Z^-1
  PoseResidual consistency;   // S_i X T_i against Z
};

struct HandEyeSolution {
  std::vector<std::pair<HandEyeMethod, Pose>> methods;  // X by each method solved
  Pose cam_from_hand;                                   // X: chosen method, refined when asked
  Pose Z;                                               // S_i X T_i
  std::vector<std::size_t> used;                        // indices of the captures used
  std::vector<CaptureResidual> residuals;               // one per used capture
  std::optional<ReprojectionRefinement> refinement;
  double mean_pnp_rms_px = 0.0;
  double mean_chain_rms_px = 0.0;
};

// The linear step shared by every input kind: degeneracy checks, X by the chosen
// method (and every other one with compare_all), then Z for that X. Fills
// solution.methods, cam_from_hand and Z. Throws DegenerateInputError.
void solve_linear_hand_eye(const HandEyeData& data, const HandEyeOptions& options, HandEyeSolution& solution);

// hand_from_base[i] is T_i of detections[i]. Throws DegenerateInputError (degeneracy checks).
HandEyeSolution solve_hand_eye_captures(const std::vector<DetectedCapture>& detections,
                                        const std::vector<Pose>& hand_from_base, const PinholeCamera& camera,
                                        const BoardSpec& board, const HandEyeOptions& options);

// Recomputes solution.residuals and the means for the current X and Z.
void update_residuals(HandEyeSolution& solution, const std::vector<DetectedCapture>& detections,
                      const std::vector<Pose>& hand_from_base, const PinholeCamera& camera, const BoardSpec& board);

}  // namespace orslam::calib
