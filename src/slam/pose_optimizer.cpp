#include "slam/pose_optimizer.h"

#include <cmath>
#include <limits>

#include <Eigen/Cholesky>

namespace orslam::slam {

Eigen::Vector3d project_stereo(const Intrinsics& k, const Eigen::Vector3d& p) {
  const double inv_z = 1.0 / p.z();
  const double u = k.fx * p.x() * inv_z + k.cx;
  return {u, k.fy * p.y() * inv_z + k.cy, u - k.bf * inv_z};
}

Eigen::Matrix<double, 3, 6> project_stereo_jacobian(const Intrinsics& k, const Eigen::Vector3d& p) {
  const double inv_z = 1.0 / p.z(), inv_z2 = inv_z * inv_z;
  Eigen::Matrix3d d_proj;  // d(u, v, ur) / d(point_cam)
  d_proj << k.fx * inv_z, 0.0, -k.fx * p.x() * inv_z2,  //
      0.0, k.fy * inv_z, -k.fy * p.y() * inv_z2,        //
      k.fx * inv_z, 0.0, -k.fx * p.x() * inv_z2 + k.bf * inv_z2;
  // d(exp(xi) p) / d xi at 0 = [I, -[p]x]
  Eigen::Matrix<double, 3, 6> d_point;
  d_point.leftCols<3>().setIdentity();
  d_point.rightCols<3>() = -skew(p);
  return d_proj * d_point;
}

PoseOptimizerResult optimize_pose(const Intrinsics& k, const Pose& initial, const std::vector<PoseObservation>& obs,
                                  const PoseOptimizerOptions& options) {
  PoseOptimizerResult result;
  result.cam_from_world = initial;
  const std::size_t n = obs.size();
  result.inlier.assign(n, 1);
  if (n < 3) {
    result.inliers = 0;
    std::fill(result.inlier.begin(), result.inlier.end(), 0);
    return result;
  }
  const double delta_mono = std::sqrt(options.chi2_mono), delta_stereo = std::sqrt(options.chi2_stereo);
  Pose pose = make_pose(orthonormalize(initial.linear()), initial.translation());  // see the header
  for (int round = 0; round < options.rounds; ++round) {
    const bool robust = round < 2;  // as ORB-SLAM: the kernel is dropped in the last rounds
    double last_cost = std::numeric_limits<double>::max();
    for (int it = 0; it < options.iterations; ++it) {
      Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
      Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Zero();
      double cost = 0.0;
      int used = 0;
      for (std::size_t i = 0; i < n; ++i) {
        if (!result.inlier[i]) continue;
        const Eigen::Vector3d pc = pose * obs[i].point_world;
        if (pc.z() <= 1e-6) continue;
        const Eigen::Vector3d pred = project_stereo(k, pc);
        const Eigen::Matrix<double, 3, 6> J = project_stereo_jacobian(k, pc);
        const bool stereo = obs[i].u_right >= 0.0;
        const int rows = stereo ? 3 : 2;
        Eigen::Vector3d e(obs[i].pixel.x() - pred.x(), obs[i].pixel.y() - pred.y(),
                          stereo ? obs[i].u_right - pred.z() : 0.0);
        const double chi2 = e.squaredNorm() * obs[i].information;
        double w = obs[i].information;
        if (robust) {
          const double delta = stereo ? delta_stereo : delta_mono;
          const double r = std::sqrt(chi2);
          if (r > delta) w *= delta / r;
          cost += r > delta ? 2.0 * delta * r - delta * delta : chi2;
        } else {
          cost += chi2;
        }
        // e = obs - pred(exp(xi) T): de/dxi = -J, so H = J^T W J, b = J^T W e.
        const auto Jr = J.topRows(rows);
        H.noalias() += w * Jr.transpose() * Jr;
        b.noalias() += w * Jr.transpose() * e.head(rows);
        ++used;
      }
      if (used < 3) break;
      const Eigen::Matrix<double, 6, 1> dx = H.ldlt().solve(b);
      if (!dx.allFinite()) break;
      pose = se3_exp(dx) * pose;
      if (dx.squaredNorm() < 1e-12 || std::abs(last_cost - cost) < 1e-9 * cost) break;
      last_cost = cost;
    }
    // Classify every observation (outliers may come back, as in ORB-SLAM).
    result.inliers = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d pc = pose * obs[i].point_world;
      bool ok = pc.z() > 1e-6;
      if (ok) {
        const Eigen::Vector3d pred = project_stereo(k, pc);
        const bool stereo = obs[i].u_right >= 0.0;
        Eigen::Vector3d e(obs[i].pixel.x() - pred.x(), obs[i].pixel.y() - pred.y(),
                          stereo ? obs[i].u_right - pred.z() : 0.0);
        const double chi2 = e.squaredNorm() * obs[i].information;
        ok = chi2 <= (stereo ? options.chi2_stereo : options.chi2_mono);
      }
      result.inlier[i] = ok ? 1 : 0;
      result.inliers += ok ? 1 : 0;
    }
    if (result.inliers < 10) break;
  }
  result.cam_from_world = pose;
  return result;
}

}  // namespace orslam::slam
