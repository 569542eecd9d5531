#include "slam/pose_graph.h"

#include <array>
#include <cmath>

#include <ceres/ceres.h>

namespace orslam::slam {
namespace {

// Residual of the relative pose (Ceres' pose_graph_3d): translation error in the
// `from` frame and twice the vector part of the rotation error quaternion.
struct RelativePoseCost {
  Eigen::Vector3d t_measured;
  Eigen::Quaterniond q_measured;
  double sqrt_weight;

  template <typename T>
  bool operator()(const T* p_a, const T* q_a, const T* p_b, const T* q_b, T* residual) const {
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> pa(p_a), pb(p_b);
    const Eigen::Map<const Eigen::Quaternion<T>> qa(q_a), qb(q_b);
    const Eigen::Quaternion<T> qa_inv = qa.conjugate();
    const Eigen::Quaternion<T> q_ab = qa_inv * qb;
    const Eigen::Matrix<T, 3, 1> p_ab = qa_inv * (pb - pa);
    const Eigen::Quaternion<T> dq = q_measured.template cast<T>() * q_ab.conjugate();
    Eigen::Map<Eigen::Matrix<T, 6, 1>> r(residual);
    r.template head<3>() = T(sqrt_weight) * (p_ab - t_measured.template cast<T>());
    r.template tail<3>() = T(2.0 * sqrt_weight) * dq.vec();
    return true;
  }
};

}  // namespace

double optimize_pose_graph(std::vector<Pose>& world_from_cam, const std::vector<char>& fixed,
                           const std::vector<PoseGraphEdge>& edges, const PoseGraphOptions& options) {
  const std::size_t n = world_from_cam.size();
  std::vector<std::array<double, 3>> p(n);
  std::vector<std::array<double, 4>> q(n);  // x y z w (Eigen order)
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Quaterniond qi(world_from_cam[i].rotation());
    p[i] = {world_from_cam[i].translation().x(), world_from_cam[i].translation().y(),
            world_from_cam[i].translation().z()};
    q[i] = {qi.x(), qi.y(), qi.z(), qi.w()};
  }
  ceres::Problem problem;
  for (const auto& e : edges) {
    const auto a = static_cast<std::size_t>(e.from), b = static_cast<std::size_t>(e.to);
    auto* cost = new ceres::AutoDiffCostFunction<RelativePoseCost, 6, 3, 4, 3, 4>(new RelativePoseCost{
        e.from_from_to.translation(), Eigen::Quaterniond(e.from_from_to.rotation()), std::sqrt(e.weight)});
    problem.AddResidualBlock(cost, nullptr, p[a].data(), q[a].data(), p[b].data(), q[b].data());
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!problem.HasParameterBlock(p[i].data())) continue;
    problem.SetManifold(q[i].data(), new ceres::EigenQuaternionManifold);
    if (fixed[i]) {
      problem.SetParameterBlockConstant(p[i].data());
      problem.SetParameterBlockConstant(q[i].data());
    }
  }
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  solver.max_num_iterations = options.iterations;
  solver.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  for (std::size_t i = 0; i < n; ++i) {
    world_from_cam[i] = pose_from_tq(Eigen::Vector3d(p[i][0], p[i][1], p[i][2]),
                                     Eigen::Quaterniond(q[i][3], q[i][0], q[i][1], q[i][2]));
  }
  return summary.final_cost;
}

}  // namespace orslam::slam
