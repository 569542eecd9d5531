#include "slam/bundle_adjustment.h"

#include <array>
#include <cmath>

#include <ceres/ceres.h>
#include <ceres/rotation.h>

namespace orslam::slam {
namespace {

// Residual of one observation; pose = [angle-axis (3), translation (3)] of cam_from_world.
template <int N>
struct ReprojectionCost {
  Intrinsics k;
  Eigen::Vector2d pixel;
  double u_right;
  double sqrt_information;

  template <typename T>
  bool operator()(const T* pose, const T* point, T* residual) const {
    T p[3];
    ceres::AngleAxisRotatePoint(pose, point, p);
    p[0] += pose[3];
    p[1] += pose[4];
    p[2] += pose[5];
    const T inv_z = T(1.0) / p[2];
    const T u = T(k.fx) * p[0] * inv_z + T(k.cx);
    const T v = T(k.fy) * p[1] * inv_z + T(k.cy);
    residual[0] = T(sqrt_information) * (u - T(pixel.x()));
    residual[1] = T(sqrt_information) * (v - T(pixel.y()));
    if constexpr (N == 3) residual[2] = T(sqrt_information) * (u - T(k.bf) * inv_z - T(u_right));
    return true;
  }
};

std::array<double, 6> to_parameters(const Pose& cam_from_world) {
  std::array<double, 6> x{};
  const Eigen::Matrix3d r = cam_from_world.rotation();
  ceres::RotationMatrixToAngleAxis(ceres::ColumnMajorAdapter3x3(r.data()), x.data());
  for (int i = 0; i < 3; ++i) x[static_cast<std::size_t>(3 + i)] = cam_from_world.translation()[i];
  return x;
}

Pose from_parameters(const std::array<double, 6>& x) {
  Eigen::Matrix3d r;
  ceres::AngleAxisToRotationMatrix(x.data(), ceres::ColumnMajorAdapter3x3(r.data()));
  return make_pose(r, Eigen::Vector3d(x[3], x[4], x[5]));
}

}  // namespace

double observation_chi2(const Intrinsics& k, const Pose& cam_from_world, const Eigen::Vector3d& point,
                        const BaObservation& o) {
  const Eigen::Vector3d pc = cam_from_world * point;
  if (pc.z() <= 1e-6) return -1.0;
  const Eigen::Vector3d pred = project_stereo(k, pc);
  Eigen::Vector3d e(o.pixel.x() - pred.x(), o.pixel.y() - pred.y(), o.u_right >= 0 ? o.u_right - pred.z() : 0.0);
  return e.squaredNorm() * o.information;
}

BaResult bundle_adjust(BaProblem& problem, const BaOptions& options) {
  BaResult result;
  const std::size_t n_obs = problem.observations.size();
  result.inlier.assign(n_obs, 1);
  if (n_obs == 0) return result;
  std::vector<std::array<double, 6>> poses;
  poses.reserve(problem.cam_from_world.size());
  for (const Pose& p : problem.cam_from_world) poses.push_back(to_parameters(p));
  std::vector<std::array<double, 3>> points;
  points.reserve(problem.points.size());
  for (const auto& p : problem.points) points.push_back({p.x(), p.y(), p.z()});

  const auto classify = [&]() {
    for (std::size_t i = 0; i < n_obs; ++i) {
      const auto& o = problem.observations[i];
      const Pose pose = from_parameters(poses[static_cast<std::size_t>(o.pose)]);
      const auto& x = points[static_cast<std::size_t>(o.point)];
      const double chi2 = observation_chi2(problem.intrinsics, pose, {x[0], x[1], x[2]}, o);
      result.inlier[i] = chi2 >= 0.0 && chi2 <= (o.u_right >= 0 ? options.chi2_stereo : options.chi2_mono);
    }
  };
  const auto solve = [&](int iterations, bool only_inliers) {
    ceres::Problem::Options problem_options;
    problem_options.loss_function_ownership = ceres::TAKE_OWNERSHIP;
    ceres::Problem ceres_problem(problem_options);
    for (std::size_t i = 0; i < n_obs; ++i) {
      if (only_inliers && !result.inlier[i]) continue;
      const auto& o = problem.observations[i];
      const double s = std::sqrt(o.information);
      ceres::CostFunction* cost = nullptr;
      ceres::LossFunction* loss = nullptr;
      if (o.u_right >= 0) {
        cost = new ceres::AutoDiffCostFunction<ReprojectionCost<3>, 3, 6, 3>(
            new ReprojectionCost<3>{problem.intrinsics, o.pixel, o.u_right, s});
        loss = new ceres::HuberLoss(std::sqrt(options.chi2_stereo));
      } else {
        cost = new ceres::AutoDiffCostFunction<ReprojectionCost<2>, 2, 6, 3>(
            new ReprojectionCost<2>{problem.intrinsics, o.pixel, -1.0, s});
        loss = new ceres::HuberLoss(std::sqrt(options.chi2_mono));
      }
      ceres_problem.AddResidualBlock(cost, loss, poses[static_cast<std::size_t>(o.pose)].data(),
                                     points[static_cast<std::size_t>(o.point)].data());
    }
    for (std::size_t p = 0; p < poses.size(); ++p) {
      if (problem.pose_fixed[p] && ceres_problem.HasParameterBlock(poses[p].data())) {
        ceres_problem.SetParameterBlockConstant(poses[p].data());
      }
    }
    ceres::Solver::Options solver;
    solver.linear_solver_type = ceres::SPARSE_SCHUR;
    solver.max_num_iterations = iterations;
    solver.num_threads = options.threads;
    solver.minimizer_progress_to_stdout = false;
    solver.logging_type = ceres::SILENT;
    ceres::Solver::Summary summary;
    ceres::Solve(solver, &ceres_problem, &summary);
    return summary;
  };

  const auto first = solve(options.iterations_first, false);
  result.initial_cost = first.initial_cost;
  result.final_cost = first.final_cost;
  classify();
  if (options.iterations_second > 0) {
    const auto second = solve(options.iterations_second, true);
    result.final_cost = second.final_cost;
    classify();
  }
  for (std::size_t p = 0; p < poses.size(); ++p) {
    if (!problem.pose_fixed[p]) problem.cam_from_world[p] = from_parameters(poses[p]);
  }
  for (std::size_t i = 0; i < points.size(); ++i) problem.points[i] = {points[i][0], points[i][1], points[i][2]};
  return result;
}

}  // namespace orslam::slam
