#pragma once
// Hand-eye calibration AX = XB (DESIGN.md "Frames and transforms").
//
// One problem covers both mounts. Per capture i the inputs are
//   S_i = board_from_cam   (inverse of the PnP pose) and
//   T_i = hand_from_base   (inverse of the robot's base_from_hand),
// and the unknown X = cam_from_hand makes Z = S_i X T_i = board_from_hand_chain constant:
//   eye-in-hand (camera on the flange / OP link): X = cam_from_flange, Z = board_from_base;
//   eye-to-hand (camera on the base, board on the flange): swap the roles, S_i = board_from_cam,
//   T_i = base_from_flange, X = cam_from_base, Z = board_from_flange.
// Pairs (i, j) give A X = X B with A = S_j^-1 S_i and B = T_j T_i^-1 (the paper's equation).
#include <string>
#include <vector>

#include "geometry/se3.h"

namespace orslam::calib {

struct HandEyeData {
  std::vector<Pose> board_from_cam;   // S_i
  std::vector<Pose> hand_from_base;   // T_i
  void validate() const;              // Error on size mismatch
};

enum class HandEyeMethod { andreff, cv_tsai, cv_park, cv_horaud, cv_andreff, cv_daniilidis };

// "andreff" (ours), "tsai", "park", "horaud", "cv_andreff", "daniilidis"; ConfigError otherwise.
HandEyeMethod parse_hand_eye_method(const std::string& name);
std::string method_name(HandEyeMethod method);
std::vector<HandEyeMethod> all_hand_eye_methods();

struct MotionPair {
  Pose A;  // S_j^-1 S_i
  Pose B;  // T_j T_i^-1
};
// All pairs i < j.
std::vector<MotionPair> relative_motions(const HandEyeData& data);

// Andreff, Horaud, Espiau 1999, "On-line hand-eye calibration" (3DIM), linear form:
// R_A R_X = R_X R_B  <=>  (I3 (x) R_A - R_B^T (x) I3) vec(R_X) = 0 (column-major vec);
// vec(R_X) is the null vector of the stacked system, scaled to det = 1 and projected on
// SO(3); then (R_A - I) t_X = R_X t_B - t_A by linear least squares.
// Throws DegenerateInputError when fewer than 2 motions are given.
Pose solve_ax_xb_andreff(const std::vector<MotionPair>& motions);

struct DegeneracyOptions {
  int min_captures = 3;
  double min_rotation_deg = 2.0;     // at least two robot motions must rotate this much
  double min_axis_angle_deg = 5.0;   // and their rotation axes must differ by this much
  void validate() const;
};

// Throws DegenerateInputError with a clear message when the captures cannot determine X:
// fewer than min_captures, no two motions with a rotation >= min_rotation_deg, or all
// rotation axes within min_axis_angle_deg of each other (rotation about that axis is free).
void check_motion_diversity(const HandEyeData& data, const DegeneracyOptions& options = {});

// X = cam_from_hand by the chosen method (ours or OpenCV's cv::calibrateHandEye).
Pose solve_hand_eye(const HandEyeData& data, HandEyeMethod method);

// Mean on SE(3): Karcher mean of the rotations (iterated so3 log/exp), arithmetic mean
// of the translations. Never entry-wise matrix averaging. Error when empty.
Pose pose_mean(const std::vector<Pose>& poses);

// Z = mean over i of S_i X T_i.
Pose constant_transform(const HandEyeData& data, const Pose& cam_from_hand);

struct PoseResidual {
  double rotation_deg = 0.0;
  double translation_mm = 0.0;
};
// Per capture: S_i X T_i against Z (the AX = XB consistency of capture i).
std::vector<PoseResidual> consistency(const HandEyeData& data, const Pose& cam_from_hand, const Pose& Z);
// Error of `estimate` against `truth`: angle of truth^-1 estimate and translation difference.
PoseResidual pose_error(const Pose& estimate, const Pose& truth);

}  // namespace orslam::calib
