#include "calib/synthetic.h"

#include <numbers>

namespace orslam::calib {
namespace {

constexpr double kRad = std::numbers::pi / 180.0;

double uniform(std::mt19937& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }
double random_sign(std::mt19937& rng) { return uniform(rng, -1.0, 1.0) < 0.0 ? -1.0 : 1.0; }

// OpenCV's generatePose with random signs: rotation vector theta * axis (axis uniform in the
// cube, not normalized), translation components with magnitude in [t_min, t_max].
Pose generate_pose(std::mt19937& rng, double theta_min, double theta_max, double t_min, double t_max) {
  Eigen::Vector3d axis(uniform(rng, -1.0, 1.0), uniform(rng, -1.0, 1.0), uniform(rng, -1.0, 1.0));
  const double theta = uniform(rng, theta_min, theta_max) * random_sign(rng);
  Eigen::Vector3d t;
  for (int i = 0; i < 3; ++i) t[i] = uniform(rng, t_min, t_max);
  for (int i = 0; i < 3; ++i) t[i] *= random_sign(rng);
  return make_pose(so3_exp(theta * axis), t);
}

Pose perturb(std::mt19937& rng, const Pose& pose, double rotation_sigma, double translation_sigma) {
  std::normal_distribution<double> nr(0.0, rotation_sigma);
  std::normal_distribution<double> nt(0.0, translation_sigma);
  Eigen::Vector3d rvec = so3_log(pose.linear());
  for (int i = 0; i < 3; ++i) rvec[i] += nr(rng);
  Eigen::Vector3d t = pose.translation();
  for (int i = 0; i < 3; ++i) t[i] += nt(rng);
  return make_pose(so3_exp(rvec), t);
}

}  // namespace

SyntheticHandEye simulate_hand_eye(std::mt19937& rng, int n_poses, const PoseNoise* noise) {
  const Pose hand_from_cam = generate_pose(rng, 10.0 * kRad, 50.0 * kRad, 0.05, 0.5);     // cam2gripper
  const Pose base_from_board = generate_pose(rng, 5.0 * kRad, 85.0 * kRad, 0.5, 3.5);     // target2base
  SyntheticHandEye out;
  out.cam_from_hand = hand_from_cam.inverse();
  out.board_from_base = base_from_board.inverse();
  for (int i = 0; i < n_poses; ++i) {
    Pose base_from_hand = generate_pose(rng, 5.0 * kRad, 45.0 * kRad, 0.5, 1.5);          // gripper2base
    Pose cam_from_board = out.cam_from_hand * base_from_hand.inverse() * base_from_board;  // target2cam
    if (noise) {
      cam_from_board = perturb(rng, cam_from_board, noise->target_rotation_rad, noise->target_translation_m);
      base_from_hand = perturb(rng, base_from_hand, noise->robot_rotation_rad, noise->robot_translation_m);
    }
    out.data.board_from_cam.push_back(cam_from_board.inverse());
    out.data.hand_from_base.push_back(base_from_hand.inverse());
  }
  return out;
}

}  // namespace orslam::calib
