#include "calib/refine.h"

#include <cmath>

#include <ceres/ceres.h>
#include <ceres/rotation.h>
#include <fmt/format.h>

#include "core/error.h"

namespace orslam::calib {
namespace {

// A pose as Ceres parameter blocks: quaternion (Eigen order x, y, z, w) and translation.
struct PoseBlock {
  std::array<double, 4> q{};
  std::array<double, 3> t{};

  explicit PoseBlock(const Pose& pose) {
    Eigen::Quaterniond quat(pose.linear());
    quat.normalize();
    q = {quat.x(), quat.y(), quat.z(), quat.w()};
    t = {pose.translation().x(), pose.translation().y(), pose.translation().z()};
  }
  Pose pose() const { return pose_from_tq(t[0], t[1], t[2], q[0], q[1], q[2], q[3]); }
  void add_to(ceres::Problem& problem) {
    problem.AddParameterBlock(q.data(), 4, new ceres::EigenQuaternionManifold);
    problem.AddParameterBlock(t.data(), 3);
  }
};

template <typename T>
Eigen::Matrix<T, 3, 1> transform(const T* q, const T* t, const Eigen::Matrix<T, 3, 1>& p) {
  const Eigen::Map<const Eigen::Quaternion<T>> quat(q);
  return quat * p + Eigen::Map<const Eigen::Matrix<T, 3, 1>>(t);
}

// Pinhole projection with OpenCV's distortion (k1 k2 p1 p2 [k3 [k4 k5 k6]]).
struct Intrinsics {
  double fx, fy, cx, cy;
  std::array<double, 8> d{};  // zero-padded

  explicit Intrinsics(const PinholeCamera& c) : fx(c.fx), fy(c.fy), cx(c.cx), cy(c.cy) {
    for (std::size_t i = 0; i < c.distortion.size() && i < d.size(); ++i) d[i] = c.distortion[i];
  }

  template <typename T>
  void project(const Eigen::Matrix<T, 3, 1>& p, T* uv) const {
    const T x = p.x() / p.z();
    const T y = p.y() / p.z();
    const T r2 = x * x + y * y;
    const T radial = (1.0 + r2 * (d[0] + r2 * (d[1] + r2 * d[4]))) / (1.0 + r2 * (d[5] + r2 * (d[6] + r2 * d[7])));
    const T xd = x * radial + 2.0 * d[2] * x * y + d[3] * (r2 + 2.0 * x * x);
    const T yd = y * radial + d[2] * (r2 + 2.0 * y * y) + 2.0 * d[3] * x * y;
    uv[0] = fx * xd + cx;
    uv[1] = fy * yd + cy;
  }
};

// Hand camera: p = X * exp(d) * T_i * W * P with W = base_from_board = Z^-1 and the robot
// pose correction d = [rho; theta] (rotation vector): exp(d) q = R(theta) q + rho to first order.
struct HandCornerCost {
  const Intrinsics* intrinsics;
  Eigen::Vector3d point_board;  // P_board
  Eigen::Vector2d observed;
  Pose hand_from_base;
  double inv_sigma;

  template <typename T>
  bool operator()(const T* qx, const T* tx, const T* qw, const T* tw, const T* d, T* residual) const {
    const Eigen::Matrix<T, 3, 1> p_base = transform(qw, tw, Eigen::Matrix<T, 3, 1>(point_board.cast<T>()));
    const Eigen::Matrix<T, 3, 1> p_measured = hand_from_base.linear().cast<T>() * p_base + hand_from_base.translation().cast<T>();
    Eigen::Matrix<T, 3, 1> p_hand;
    ceres::AngleAxisRotatePoint(d + 3, p_measured.data(), p_hand.data());
    p_hand += Eigen::Map<const Eigen::Matrix<T, 3, 1>>(d);
    const Eigen::Matrix<T, 3, 1> p_cam = transform(qx, tx, p_hand);
    T uv[2];
    intrinsics->project(p_cam, uv);
    residual[0] = (uv[0] - observed.x()) * inv_sigma;
    residual[1] = (uv[1] - observed.y()) * inv_sigma;
    return true;
  }
};

// Gaussian prior of a robot pose correction d = [rho; theta].
struct RobotPriorCost {
  double inv_translation_sigma;
  double inv_rotation_sigma;

  template <typename T>
  bool operator()(const T* d, T* residual) const {
    for (int i = 0; i < 3; ++i) residual[i] = d[i] * inv_translation_sigma;
    for (int i = 3; i < 6; ++i) residual[i] = d[i] * inv_rotation_sigma;
    return true;
  }
};

// Static camera: p = Y * W * P.
struct StaticCornerCost {
  const Intrinsics* intrinsics;
  Eigen::Vector3d point_board;
  Eigen::Vector2d observed;
  double inv_sigma;

  template <typename T>
  bool operator()(const T* qy, const T* ty, const T* qw, const T* tw, T* residual) const {
    const Eigen::Matrix<T, 3, 1> p_cam = transform(qy, ty, transform(qw, tw, Eigen::Matrix<T, 3, 1>(point_board.cast<T>())));
    T uv[2];
    intrinsics->project(p_cam, uv);
    residual[0] = (uv[0] - observed.x()) * inv_sigma;
    residual[1] = (uv[1] - observed.y()) * inv_sigma;
    return true;
  }
};

Eigen::Matrix<double, 6, 6> adjoint(const Pose& pose) {
  Eigen::Matrix<double, 6, 6> ad = Eigen::Matrix<double, 6, 6>::Zero();
  const Eigen::Matrix3d r = pose.linear();
  ad.block<3, 3>(0, 0) = r;
  ad.block<3, 3>(0, 3) = skew(pose.translation()) * r;
  ad.block<3, 3>(3, 3) = r;
  return ad;
}

// Covariance, in the left tangent [rho; theta], of a pose whose rotation is perturbed on
// the right by N(0, sr^2 I) and whose translation by N(0, st^2 I): rho = dt + [t]x R dphi.
Eigen::Matrix<double, 6, 6> measured_pose_covariance(const Pose& pose, double rotation_sigma, double translation_sigma) {
  Eigen::Matrix<double, 6, 6> j = Eigen::Matrix<double, 6, 6>::Zero();
  const Eigen::Matrix3d r = pose.linear();
  j.block<3, 3>(0, 0) = Eigen::Matrix3d::Identity();
  j.block<3, 3>(0, 3) = skew(pose.translation()) * r;
  j.block<3, 3>(3, 3) = r;
  Eigen::Matrix<double, 6, 6> s = Eigen::Matrix<double, 6, 6>::Zero();
  s.diagonal() << Eigen::Vector3d::Constant(translation_sigma * translation_sigma),
      Eigen::Vector3d::Constant(rotation_sigma * rotation_sigma);
  return j * s * j.transpose();
}

// r = whitening * [t(E); angle_axis(E)], E = G * Xinv * C * W^-1 (identity when consistent).
struct PoseChainCost {
  Pose base_from_hand;   // G_i = T_i^-1
  Pose cam_from_board;   // C_i = S_i^-1
  Eigen::Matrix<double, 6, 6> whitening;

  template <typename T>
  bool operator()(const T* qxi, const T* txi, const T* qw, const T* tw, T* residual) const {
    using Q = Eigen::Quaternion<T>;
    using V = Eigen::Matrix<T, 3, 1>;
    const Q q_xinv = Eigen::Map<const Q>(qxi);
    const V t_xinv = Eigen::Map<const V>(txi);
    const Q q_w = Eigen::Map<const Q>(qw);
    const V t_w = Eigen::Map<const V>(tw);
    const Q q_g(base_from_hand.linear().cast<T>());
    const V t_g = base_from_hand.translation().cast<T>();
    const Q q_c(cam_from_board.linear().cast<T>());
    const V t_c = cam_from_board.translation().cast<T>();
    // E = G * Xinv * C * W^-1
    const Q q_gxc = q_g * q_xinv * q_c;
    const V t_gxc = q_g * (q_xinv * t_c + t_xinv) + t_g;
    const Q q_winv = q_w.conjugate();
    const V t_winv = -(q_winv * t_w);
    const Q q_e = q_gxc * q_winv;
    const V t_e = q_gxc * t_winv + t_gxc;
    T quat_wxyz[4] = {q_e.w(), q_e.x(), q_e.y(), q_e.z()};
    Eigen::Matrix<T, 6, 1> r;
    r.template head<3>() = t_e;
    T aa[3];
    ceres::QuaternionToAngleAxis(quat_wxyz, aa);
    r(3) = aa[0];
    r(4) = aa[1];
    r(5) = aa[2];
    Eigen::Map<Eigen::Matrix<T, 6, 1>> out(residual);
    out = whitening.cast<T>() * r;
    return true;
  }
};

void solve(ceres::Problem& problem, int max_iterations, ceres::Solver::Summary& summary) {
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = max_iterations;
  options.function_tolerance = 1e-14;
  options.gradient_tolerance = 1e-14;
  options.parameter_tolerance = 1e-14;
  options.num_threads = 1;
  ceres::Solve(options, &problem, &summary);
}

}  // namespace

void RefineOptions::validate() const {
  if (max_iterations < 1) throw ConfigError("refinement needs at least one iteration");
  if (huber_px < 0.0) throw ConfigError("huber_px must be >= 0");
  if (!(pixel_sigma > 0.0)) throw ConfigError("pixel_sigma must be positive");
  if (robot_rotation_sigma_rad < 0.0 || robot_translation_sigma_m < 0.0) throw ConfigError("robot sigmas must be >= 0");
}

void ReprojectionInput::validate() const {
  board.validate();
  hand_camera.validate();
  if (hand_corners.size() != hand_from_base.size()) throw Error("refinement: corner lists and robot poses differ in number");
  const auto check = [&](const std::vector<std::vector<Eigen::Vector2d>>& lists) {
    for (const auto& corners : lists) {
      if (corners.size() != static_cast<std::size_t>(board.corner_count())) {
        throw Error(fmt::format("refinement: a capture has {} corners, the board {}", corners.size(), board.corner_count()));
      }
    }
  };
  check(hand_corners);
  check(static_corners);
  if (!static_corners.empty() && !static_camera) throw Error("refinement: static corners without a static camera");
  if (static_camera) static_camera->validate();
}

ReprojectionRefinement refine_reprojection(const ReprojectionInput& input, const Pose& cam_from_hand,
                                           const Pose& board_from_base, const std::optional<Pose>& static_cam_from_base,
                                           const RefineOptions& options) {
  input.validate();
  options.validate();
  const bool with_static = input.static_camera && !input.static_corners.empty() && static_cam_from_base;
  PoseBlock x(cam_from_hand);
  PoseBlock w(board_from_base.inverse());
  PoseBlock y(with_static ? *static_cam_from_base : Pose::Identity());
  const Intrinsics hand_intrinsics(input.hand_camera);
  const Intrinsics static_intrinsics(input.static_camera ? *input.static_camera : input.hand_camera);
  const std::vector<Eigen::Vector3d> object = input.board.object_points();

  ceres::Problem problem;
  x.add_to(problem);
  w.add_to(problem);
  if (with_static) y.add_to(problem);
  const auto loss = [&]() -> ceres::LossFunction* {
    return options.huber_px > 0.0 ? new ceres::HuberLoss(options.huber_px) : nullptr;
  };
  const double inv_sigma = 1.0 / options.pixel_sigma;
  const bool correct_robot = options.robot_rotation_sigma_rad > 0.0 && options.robot_translation_sigma_m > 0.0;
  std::vector<std::array<double, 6>> corrections(input.hand_corners.size(), std::array<double, 6>{});
  for (std::size_t i = 0; i < input.hand_corners.size(); ++i) {
    for (std::size_t k = 0; k < object.size(); ++k) {
      auto* cost = new ceres::AutoDiffCostFunction<HandCornerCost, 2, 4, 3, 4, 3, 6>(
          new HandCornerCost{&hand_intrinsics, object[k], input.hand_corners[i][k], input.hand_from_base[i], inv_sigma});
      problem.AddResidualBlock(cost, loss(), x.q.data(), x.t.data(), w.q.data(), w.t.data(), corrections[i].data());
    }
    if (correct_robot) {
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<RobotPriorCost, 6, 6>(new RobotPriorCost{
                                   1.0 / options.robot_translation_sigma_m, 1.0 / options.robot_rotation_sigma_rad}),
                               nullptr, corrections[i].data());
    } else {
      problem.SetParameterBlockConstant(corrections[i].data());
    }
  }
  if (with_static) {
    for (const auto& corners : input.static_corners) {
      for (std::size_t k = 0; k < object.size(); ++k) {
        auto* cost = new ceres::AutoDiffCostFunction<StaticCornerCost, 2, 4, 3, 4, 3>(
            new StaticCornerCost{&static_intrinsics, object[k], corners[k], inv_sigma});
        problem.AddResidualBlock(cost, loss(), y.q.data(), y.t.data(), w.q.data(), w.t.data());
      }
    }
  }

  const auto errors = [&](std::vector<double>& hand_rms, std::vector<double>& static_rms) {
    const Pose X = x.pose();
    const Pose W = w.pose();
    std::vector<double> all;
    hand_rms.clear();
    static_rms.clear();
    for (std::size_t i = 0; i < input.hand_corners.size(); ++i) {
      const auto e = reprojection_errors(input.hand_corners[i], input.board, input.hand_camera, X * input.hand_from_base[i] * W);
      hand_rms.push_back(rms(e));
      all.insert(all.end(), e.begin(), e.end());
    }
    if (with_static) {
      for (const auto& corners : input.static_corners) {
        const auto e = reprojection_errors(corners, input.board, *input.static_camera, y.pose() * W);
        static_rms.push_back(rms(e));
        all.insert(all.end(), e.begin(), e.end());
      }
    }
    return rms(all);
  };

  ReprojectionRefinement result;
  result.initial_rms_px = errors(result.hand_rms_px, result.static_rms_px);
  ceres::Solver::Summary summary;
  solve(problem, options.max_iterations, summary);
  result.converged = summary.termination_type == ceres::CONVERGENCE;
  result.final_rms_px = errors(result.hand_rms_px, result.static_rms_px);
  result.cam_from_hand = x.pose();
  result.board_from_base = w.pose().inverse();
  if (with_static) result.static_cam_from_base = y.pose();
  return result;
}

void PoseNoise::validate() const {
  if (!(target_rotation_rad > 0.0 && target_translation_m > 0.0 && robot_rotation_rad > 0.0 && robot_translation_m > 0.0)) {
    throw ConfigError("pose noise standard deviations must be positive");
  }
}

PosePairRefinement refine_pose_pairs(const HandEyeData& data, const Pose& cam_from_hand, const PoseNoise& noise,
                                     int max_iterations) {
  data.validate();
  noise.validate();
  if (data.board_from_cam.size() < 3) throw DegenerateInputError("pose refinement needs at least 3 captures");
  PoseBlock xinv(cam_from_hand.inverse());
  PoseBlock w(constant_transform(data, cam_from_hand).inverse());
  PosePairRefinement result;
  // The covariances depend on X: recompute them at the current estimate and solve again.
  for (int round = 0; round < 3; ++round) {
    ceres::Problem problem;
    xinv.add_to(problem);
    w.add_to(problem);
    const Pose hand_from_cam = xinv.pose();
    for (std::size_t i = 0; i < data.board_from_cam.size(); ++i) {
      const Pose base_from_hand = data.hand_from_base[i].inverse();
      const Pose cam_from_board = data.board_from_cam[i].inverse();
      const Eigen::Matrix<double, 6, 6> ad = adjoint(base_from_hand * hand_from_cam);
      const Eigen::Matrix<double, 6, 6> covariance =
          measured_pose_covariance(base_from_hand, noise.robot_rotation_rad, noise.robot_translation_m) +
          ad * measured_pose_covariance(cam_from_board, noise.target_rotation_rad, noise.target_translation_m) *
              ad.transpose();
      // Whitening W with W^T W = covariance^-1.
      const Eigen::Matrix<double, 6, 6> whitening =
          Eigen::LLT<Eigen::Matrix<double, 6, 6>>(covariance.inverse()).matrixU();
      auto* cost = new ceres::AutoDiffCostFunction<PoseChainCost, 6, 4, 3, 4, 3>(
          new PoseChainCost{base_from_hand, cam_from_board, whitening});
      problem.AddResidualBlock(cost, nullptr, xinv.q.data(), xinv.t.data(), w.q.data(), w.t.data());
    }
    ceres::Solver::Summary summary;
    solve(problem, max_iterations, summary);
    if (round == 0) result.initial_cost = summary.initial_cost;
    result.final_cost = summary.final_cost;
  }
  result.cam_from_hand = xinv.pose().inverse();
  result.Z = w.pose().inverse();
  return result;
}

}  // namespace orslam::calib
