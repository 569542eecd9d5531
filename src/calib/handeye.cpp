#include "calib/handeye.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/SVD>
#include <fmt/format.h>
#include <opencv2/calib3d.hpp>

#include "core/error.h"

namespace orslam::calib {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

cv::Mat to_cv(const Eigen::Matrix3d& m) {
  cv::Mat out(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out.at<double>(r, c) = m(r, c);
  return out;
}

cv::Mat to_cv(const Eigen::Vector3d& v) { return (cv::Mat_<double>(3, 1) << v.x(), v.y(), v.z()); }

cv::HandEyeCalibrationMethod cv_method(HandEyeMethod method) {
  switch (method) {
    case HandEyeMethod::cv_tsai: return cv::CALIB_HAND_EYE_TSAI;
    case HandEyeMethod::cv_park: return cv::CALIB_HAND_EYE_PARK;
    case HandEyeMethod::cv_horaud: return cv::CALIB_HAND_EYE_HORAUD;
    case HandEyeMethod::cv_andreff: return cv::CALIB_HAND_EYE_ANDREFF;
    case HandEyeMethod::cv_daniilidis: return cv::CALIB_HAND_EYE_DANIILIDIS;
    case HandEyeMethod::andreff: break;
  }
  throw Error("not an OpenCV hand-eye method");
}

// OpenCV solves base_from_gripper_i * gripper_from_cam * cam_from_target_i = const,
// which is the inverse of S_i X T_i = Z: gripper2base = T_i^-1, target2cam = S_i^-1,
// and its cam2gripper = X^-1.
Pose solve_opencv(const HandEyeData& data, HandEyeMethod method) {
  std::vector<cv::Mat> r_gripper2base, t_gripper2base, r_target2cam, t_target2cam;
  for (std::size_t i = 0; i < data.board_from_cam.size(); ++i) {
    const Pose base_from_hand = data.hand_from_base[i].inverse();
    const Pose cam_from_board = data.board_from_cam[i].inverse();
    r_gripper2base.push_back(to_cv(Eigen::Matrix3d(base_from_hand.linear())));
    t_gripper2base.push_back(to_cv(Eigen::Vector3d(base_from_hand.translation())));
    r_target2cam.push_back(to_cv(Eigen::Matrix3d(cam_from_board.linear())));
    t_target2cam.push_back(to_cv(Eigen::Vector3d(cam_from_board.translation())));
  }
  cv::Mat r, t;
  cv::calibrateHandEye(r_gripper2base, t_gripper2base, r_target2cam, t_target2cam, r, t, cv_method(method));
  Eigen::Matrix3d rotation;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) rotation(i, j) = r.at<double>(i, j);
  const Pose hand_from_cam = make_pose(orthonormalize(rotation), Eigen::Vector3d(t.at<double>(0), t.at<double>(1), t.at<double>(2)));
  return hand_from_cam.inverse();
}

}  // namespace

void HandEyeData::validate() const {
  if (board_from_cam.size() != hand_from_base.size()) {
    throw Error(fmt::format("hand-eye data has {} board poses but {} robot poses", board_from_cam.size(),
                            hand_from_base.size()));
  }
}

HandEyeMethod parse_hand_eye_method(const std::string& name) {
  for (HandEyeMethod m : all_hand_eye_methods()) {
    if (method_name(m) == name) return m;
  }
  throw ConfigError(fmt::format("unknown hand-eye method '{}' (andreff, tsai, park, horaud, cv_andreff, daniilidis)", name));
}

std::string method_name(HandEyeMethod method) {
  switch (method) {
    case HandEyeMethod::andreff: return "andreff";
    case HandEyeMethod::cv_tsai: return "tsai";
    case HandEyeMethod::cv_park: return "park";
    case HandEyeMethod::cv_horaud: return "horaud";
    case HandEyeMethod::cv_andreff: return "cv_andreff";
    case HandEyeMethod::cv_daniilidis: return "daniilidis";
  }
  return "?";
}

std::vector<HandEyeMethod> all_hand_eye_methods() {
  return {HandEyeMethod::andreff, HandEyeMethod::cv_tsai, HandEyeMethod::cv_park, HandEyeMethod::cv_horaud,
          HandEyeMethod::cv_andreff, HandEyeMethod::cv_daniilidis};
}

std::vector<MotionPair> relative_motions(const HandEyeData& data) {
  data.validate();
  std::vector<MotionPair> motions;
  const std::size_t n = data.board_from_cam.size();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      motions.push_back({data.board_from_cam[j].inverse() * data.board_from_cam[i],
                         data.hand_from_base[j] * data.hand_from_base[i].inverse()});
    }
  }
  return motions;
}

Pose solve_ax_xb_andreff(const std::vector<MotionPair>& motions) {
  if (motions.size() < 2) throw DegenerateInputError(fmt::format("AX=XB needs at least 2 motions, got {}", motions.size()));
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  // Rotation: normal equations of the stacked 9x9 blocks M_k = I (x) R_A - R_B^T (x) I.
  Eigen::Matrix<double, 9, 9> normal = Eigen::Matrix<double, 9, 9>::Zero();
  for (const MotionPair& m : motions) {
    const Eigen::Matrix3d ra = m.A.linear();
    const Eigen::Matrix3d rb = m.B.linear();
    Eigen::Matrix<double, 9, 9> block;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) {
        // Block (r, c) of I (x) R_A is delta_rc R_A; of R_B^T (x) I it is R_B(c, r) I.
        block.block<3, 3>(3 * r, 3 * c) = (r == c ? ra : Eigen::Matrix3d::Zero()) - rb(c, r) * I;
      }
    }
    normal += block.transpose() * block;
  }
  Eigen::JacobiSVD<Eigen::Matrix<double, 9, 9>> svd(normal, Eigen::ComputeFullV);
  const Eigen::Matrix<double, 9, 1> v = svd.matrixV().col(8);
  Eigen::Matrix3d rx = Eigen::Map<const Eigen::Matrix3d>(v.data());  // column-major vec
  const double det = rx.determinant();
  if (std::abs(det) < 1e-12) throw DegenerateInputError("AX=XB: the rotation null space is degenerate");
  rx /= std::cbrt(det);  // det = +1 fixes sign and scale
  rx = orthonormalize(rx);
  // Translation: (R_A - I) t_X = R_X t_B - t_A, least squares.
  Eigen::Matrix3d lhs = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (const MotionPair& m : motions) {
    const Eigen::Matrix3d c = m.A.linear() - I;
    lhs += c.transpose() * c;
    rhs += c.transpose() * (rx * m.B.translation() - m.A.translation());
  }
  return make_pose(rx, lhs.ldlt().solve(rhs));
}

void DegeneracyOptions::validate() const {
  if (min_captures < 3) throw ConfigError("min_captures must be at least 3");
  if (!(min_rotation_deg > 0.0)) throw ConfigError("min_rotation_deg must be positive");
  if (!(min_axis_angle_deg > 0.0 && min_axis_angle_deg < 90.0)) throw ConfigError("min_axis_angle_deg must be in (0, 90)");
}

void check_motion_diversity(const HandEyeData& data, const DegeneracyOptions& options) {
  options.validate();
  data.validate();
  const std::size_t n = data.hand_from_base.size();
  if (n < static_cast<std::size_t>(options.min_captures)) {
    throw DegenerateInputError(fmt::format("hand-eye calibration needs at least {} usable captures, got {}",
                                           options.min_captures, n));
  }
  std::vector<Eigen::Vector3d> axes;
  double largest_deg = 0.0;
  for (const MotionPair& m : relative_motions(data)) {
    const Eigen::Vector3d phi = so3_log(m.B.linear());
    const double angle_deg = phi.norm() * kDeg;
    largest_deg = std::max(largest_deg, angle_deg);
    if (angle_deg >= options.min_rotation_deg) axes.push_back(phi.normalized());
  }
  if (axes.size() < 2) {
    throw DegenerateInputError(fmt::format(
        "robot rotations too small: fewer than two motions rotate by {:.1f} deg or more (largest {:.2f} deg); "
        "rotate the hand between captures",
        options.min_rotation_deg, largest_deg));
  }
  double widest_deg = 0.0;
  for (std::size_t a = 0; a < axes.size(); ++a) {
    for (std::size_t b = a + 1; b < axes.size(); ++b) {
      const double cosine = std::min(1.0, std::abs(axes[a].dot(axes[b])));
      widest_deg = std::max(widest_deg, std::acos(cosine) * kDeg);
    }
  }
  if (widest_deg < options.min_axis_angle_deg) {
    throw DegenerateInputError(fmt::format(
        "robot rotation axes nearly parallel (widest angle between axes {:.2f} deg < {:.1f} deg): "
        "the rotation about that axis is undetermined; rotate about at least two different axes",
        widest_deg, options.min_axis_angle_deg));
  }
}

Pose solve_hand_eye(const HandEyeData& data, HandEyeMethod method) {
  data.validate();
  if (method == HandEyeMethod::andreff) return solve_ax_xb_andreff(relative_motions(data));
  if (data.board_from_cam.size() < 3) throw DegenerateInputError("OpenCV's hand-eye methods need at least 3 captures");
  return solve_opencv(data, method);
}

Pose pose_mean(const std::vector<Pose>& poses) {
  if (poses.empty()) throw Error("mean of an empty set of poses");
  Eigen::Matrix3d mean = poses.front().linear();
  for (int iteration = 0; iteration < 20; ++iteration) {
    Eigen::Vector3d step = Eigen::Vector3d::Zero();
    for (const Pose& p : poses) step += so3_log(mean.transpose() * p.linear());
    step /= static_cast<double>(poses.size());
    mean = mean * so3_exp(step);
    if (step.norm() < 1e-14) break;
  }
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  for (const Pose& p : poses) t += p.translation();
  return make_pose(orthonormalize(mean), t / static_cast<double>(poses.size()));
}

Pose constant_transform(const HandEyeData& data, const Pose& cam_from_hand) {
  data.validate();
  std::vector<Pose> z;
  for (std::size_t i = 0; i < data.board_from_cam.size(); ++i) {
    z.push_back(data.board_from_cam[i] * cam_from_hand * data.hand_from_base[i]);
  }
  return pose_mean(z);
}

PoseResidual pose_error(const Pose& estimate, const Pose& truth) {
  return {rotation_angle(truth.linear().transpose() * estimate.linear()) * kDeg,
          (estimate.translation() - truth.translation()).norm() * 1000.0};
}

std::vector<PoseResidual> consistency(const HandEyeData& data, const Pose& cam_from_hand, const Pose& Z) {
  data.validate();
  std::vector<PoseResidual> out;
  for (std::size_t i = 0; i < data.board_from_cam.size(); ++i) {
    out.push_back(pose_error(data.board_from_cam[i] * cam_from_hand * data.hand_from_base[i], Z));
  }
  return out;
}

}  // namespace orslam::calib
