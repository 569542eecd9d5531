#include "recon/icp.h"

#include <cmath>

#include <Eigen/Cholesky>
#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include "core/error.h"
#include "recon/point_grid.h"

namespace orslam::recon {
namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

struct LinearSystem {
  Matrix6d H = Matrix6d::Zero();
  Vector6d g = Vector6d::Zero();
  double squared_error = 0.0;
  std::size_t inliers = 0;

  LinearSystem operator+(const LinearSystem& other) const {
    return {H + other.H, g + other.g, squared_error + other.squared_error, inliers + other.inliers};
  }
};

}  // namespace

void IcpOptions::validate() const {
  if (max_iterations < 1) throw ConfigError(fmt::format("icp max_iterations = {} must be at least 1", max_iterations));
  if (!(max_correspondence_distance > 0.0)) {
    throw ConfigError(fmt::format("icp max_correspondence_distance = {} must be positive", max_correspondence_distance));
  }
  if (!(max_normal_angle > 0.0 && max_normal_angle <= M_PI / 2)) {
    throw ConfigError(fmt::format("icp max_normal_angle = {} must lie in (0, pi/2]", max_normal_angle));
  }
  if (!(damping >= 0.0)) throw ConfigError(fmt::format("icp damping = {} must be non-negative", damping));
  if (!(translation_tolerance >= 0.0) || !(rotation_tolerance >= 0.0) || !(relative_tolerance >= 0.0)) {
    throw ConfigError("icp tolerances must be non-negative");
  }
}

IcpResult icp_point_to_plane(const Points& source, const Points& target, const Normals& target_normals,
                             const Pose& initial_target_from_source, const IcpOptions& options, const Normals& source_normals) {
  options.validate();
  if (!source_normals.empty() && source_normals.size() != source.size()) {
    throw DegenerateInputError(fmt::format("icp: {} source normals for {} points", source_normals.size(), source.size()));
  }
  if (target_normals.size() != target.size()) {
    throw DegenerateInputError(fmt::format("icp: target has {} points, {} normals", target.size(), target_normals.size()));
  }
  const bool check_normals = !source_normals.empty();
  const auto min_normal_cos = static_cast<float>(std::cos(options.max_normal_angle));
  const auto max_distance = static_cast<float>(options.max_correspondence_distance);
  // Cells as wide as the largest pair distance: a source point reads its own cell and the
  // neighbours it lies close to, at most 27 (a tenth of a k-d tree's build on the maps).
  const PointGrid target_grid(target, max_distance);
  // The point-to-plane system (and residual) of the pairs at a pose.
  const auto linearize = [&](const Pose& target_from_source) {
    const Eigen::Matrix3f rotation = target_from_source.rotation().cast<float>();
    const Eigen::Vector3f translation = target_from_source.translation().cast<float>();
    return tbb::parallel_deterministic_reduce(
        tbb::blocked_range<std::size_t>(0, source.size(), 256), LinearSystem{},
        [&](const tbb::blocked_range<std::size_t>& range, LinearSystem sum) {
          for (std::size_t i = range.begin(); i != range.end(); ++i) {
            const Eigen::Vector3f p = rotation * source[i] + translation;
            std::uint32_t j = 0;
            float d2 = 0.0f;
            if (!target_grid.nearest(p, max_distance, j, d2)) continue;
            if (check_normals && !source_normals[i].isZero() &&
                std::abs((rotation * source_normals[i]).dot(target_normals[j])) < min_normal_cos) {
              continue;
            }
            const Eigen::Vector3d n = target_normals[j].cast<double>();
            const Eigen::Vector3d pd = p.cast<double>();
            const double r = n.dot(pd - target[j].cast<double>());
            Vector6d jacobian;  // d r / d [t; omega] for p' = p + omega x p + t
            jacobian << n, pd.cross(n);
            sum.H.selfadjointView<Eigen::Upper>().rankUpdate(jacobian);
            sum.g += jacobian * r;
            sum.squared_error += r * r;
            ++sum.inliers;
          }
          return sum;
        },
        std::plus<LinearSystem>());
  };
  IcpResult result;
  result.target_from_source = initial_target_from_source;
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    const LinearSystem system = linearize(result.target_from_source);
    const double previous_rmse = result.rmse;
    const auto previous_inliers = static_cast<double>(result.num_inliers);
    result.iterations = iteration + 1;
    result.num_inliers = system.inliers;
    result.rmse = system.inliers > 0 ? std::sqrt(system.squared_error / static_cast<double>(system.inliers)) : 0.0;
    if (iteration == 0) result.initial_rmse = result.rmse;
    const bool settled = iteration > 0 && std::abs(result.rmse - previous_rmse) <= options.relative_tolerance * previous_rmse &&
                         std::abs(static_cast<double>(system.inliers) - previous_inliers) <= options.relative_tolerance * previous_inliers;
    const Matrix6d H = system.H.selfadjointView<Eigen::Upper>();
    result.information = H;
    if (system.inliers < options.min_inliers) return result;
    // A little Levenberg-Marquardt damping bounds the step along directions the
    // overlap leaves unconstrained (e.g. a single shared plane); the fixed point
    // (g = 0) is unchanged.
    const Eigen::LDLT<Matrix6d> solver(H + Matrix6d::Identity() * (options.damping * H.trace() / 6.0));
    if (solver.info() != Eigen::Success) return result;
    const Vector6d delta = -solver.solve(system.g);
    if (!delta.allFinite()) return result;
    result.target_from_source =
        make_pose(so3_exp(delta.tail<3>()), delta.head<3>()) * result.target_from_source;
    if (settled || (delta.head<3>().norm() < options.translation_tolerance && delta.tail<3>().norm() < options.rotation_tolerance)) {
      result.converged = true;
      return result;
    }
  }
  // Out of iterations, the last step was not small: the residual where it ended (else
  // rmse and inliers were those before it, and with one iteration rmse = initial_rmse).
  const LinearSystem last = linearize(result.target_from_source);
  result.num_inliers = last.inliers;
  result.rmse = last.inliers > 0 ? std::sqrt(last.squared_error / static_cast<double>(last.inliers)) : 0.0;
  result.information = last.H.selfadjointView<Eigen::Upper>();
  return result;
}

double correction_shift(const Pose& correction, const Points& cloud) {
  if (cloud.empty()) return correction.translation().norm();
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3f& p : cloud) centroid += p.cast<double>();
  centroid /= static_cast<double>(cloud.size());
  return (correction * centroid - centroid).norm();
}

bool IcpAcceptance::accepts(const IcpResult& result, const Points& source) const {
  const Pose& correction = result.target_from_source;
  return static_cast<double>(result.num_inliers) >= min_inlier_fraction * static_cast<double>(source.size()) &&
         correction_shift(correction, source) <= max_shift && rotation_angle(correction.rotation()) <= max_rotation;
}

void IcpAcceptance::validate(std::string_view owner) const {
  if (!(min_inlier_fraction >= 0.0 && min_inlier_fraction <= 1.0)) {
    throw ConfigError(fmt::format("{} icp min_inlier_fraction = {} must lie in [0, 1]", owner, min_inlier_fraction));
  }
  if (!(max_shift > 0.0) || !(max_rotation > 0.0)) {
    throw ConfigError(fmt::format("{} icp correction limits (shift {}, rotation {}) must be positive", owner, max_shift, max_rotation));
  }
}

}  // namespace orslam::recon
