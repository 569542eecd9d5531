#include "fusion/table_geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "core/error.h"

namespace orslam::fusion {
namespace {

struct Plane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset = 0.0;
  double distance(const Eigen::Vector3f& p) const { return normal.dot(p.cast<double>()) + offset; }
};

// Least-squares plane through points (PCA: normal = smallest covariance eigenvector).
Plane fit_plane(const recon::Points& points, const std::vector<std::uint32_t>& indices) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::uint32_t i : indices) mean += points[i].cast<double>();
  mean /= static_cast<double>(indices.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (std::uint32_t i : indices) {
    const Eigen::Vector3d e = points[i].cast<double>() - mean;
    covariance += e * e.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  Plane plane;
  plane.normal = solver.eigenvectors().col(0);
  plane.offset = -plane.normal.dot(mean);
  return plane;
}

std::vector<std::uint32_t> plane_inliers(const recon::Points& points, const Plane& plane, double threshold) {
  std::vector<std::uint32_t> inliers;
  for (std::uint32_t i = 0; i < points.size(); ++i) {
    if (std::abs(plane.distance(points[i])) <= threshold) inliers.push_back(i);
  }
  return inliers;
}

}  // namespace

void TableGeometryOptions::validate() const {
  if (!(plane_threshold > 0.0)) throw ConfigError(fmt::format("plane_threshold = {} must be positive", plane_threshold));
  if (ransac_iterations < 1) throw ConfigError(fmt::format("ransac_iterations = {} must be at least 1", ransac_iterations));
  if (ransac_max_points < 3) throw ConfigError("ransac_max_points must be at least 3");
  if (up && !(up->norm() > 0.0)) throw ConfigError("the up direction must be non-zero");
  if (min_plane_points < 3) throw ConfigError("min_plane_points must be at least 3");
}

TableGeometry estimate_table_geometry(const recon::Points& points, const TableGeometryOptions& options) {
  options.validate();
  if (points.size() < options.min_plane_points) {
    throw DegenerateInputError(fmt::format("table geometry: {} points, need at least {}", points.size(), options.min_plane_points));
  }
  const std::optional<Eigen::Vector3d> up = options.up ? std::optional(options.up->normalized()) : std::nullopt;
  const double min_up_cos = std::cos(options.max_up_angle);

  // RANSAC on an even subsample.
  const std::size_t stride = (points.size() + options.ransac_max_points - 1) / options.ransac_max_points;
  recon::Points sample;
  for (std::size_t i = 0; i < points.size(); i += stride) sample.push_back(points[i]);
  std::mt19937 rng(options.seed);
  std::uniform_int_distribution<std::size_t> pick(0, sample.size() - 1);
  Plane best;
  std::size_t best_count = 0;
  for (int iteration = 0; iteration < options.ransac_iterations; ++iteration) {
    const Eigen::Vector3d a = sample[pick(rng)].cast<double>(), b = sample[pick(rng)].cast<double>(),
                          c = sample[pick(rng)].cast<double>();
    const Eigen::Vector3d cross = (b - a).cross(c - a);
    if (cross.norm() < 1e-9) continue;
    Plane candidate{cross.normalized(), 0.0};
    candidate.offset = -candidate.normal.dot(a);
    if (up && std::abs(candidate.normal.dot(*up)) < min_up_cos) continue;
    std::size_t count = 0;
    for (const auto& p : sample) count += std::abs(candidate.distance(p)) <= options.plane_threshold;
    if (count > best_count) best_count = count, best = candidate;
  }
  if (best_count < 3) throw DegenerateInputError("table geometry: RANSAC found no plane");

  // Least-squares refit on all inliers, twice (the inlier set moves with the plane).
  std::vector<std::uint32_t> inliers = plane_inliers(points, best, options.plane_threshold);
  for (int round = 0; round < 2 && inliers.size() >= 3; ++round) {
    best = fit_plane(points, inliers);
    inliers = plane_inliers(points, best, options.plane_threshold);
  }
  if (inliers.size() < options.min_plane_points) {
    throw DegenerateInputError(fmt::format("table geometry: top plane has {} inliers, need {}", inliers.size(),
                                           options.min_plane_points));
  }
  // Orientation: along `up`, else away from the off-plane points.
  if (up) {
    if (best.normal.dot(*up) < 0.0) best.normal = -best.normal, best.offset = -best.offset;
  } else {
    double below = 0.0;
    for (const auto& p : points) {
      const double d = best.distance(p);
      if (std::abs(d) > options.plane_threshold) below += d < 0.0 ? 1.0 : -1.0;
    }
    if (below < 0.0) best.normal = -best.normal, best.offset = -best.offset;
  }

  TableGeometry table;
  table.normal = best.normal;
  table.offset = best.offset;
  table.plane_inliers = inliers.size();
  double squared = 0.0;
  for (std::uint32_t i : inliers) squared += best.distance(points[i]) * best.distance(points[i]);
  table.plane_rmse = std::sqrt(squared / static_cast<double>(inliers.size()));

  // In-plane axes from the PCA of the top-plane points.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::uint32_t i : inliers) mean += points[i].cast<double>();
  mean /= static_cast<double>(inliers.size());
  mean -= best.normal * best.distance(mean.cast<float>());
  const Eigen::Vector3d helper = std::abs(best.normal.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d e1 = best.normal.cross(helper).normalized();
  const Eigen::Vector3d e2 = best.normal.cross(e1);
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
  for (std::uint32_t i : inliers) {
    const Eigen::Vector3d d = points[i].cast<double>() - mean;
    const Eigen::Vector2d q(d.dot(e1), d.dot(e2));
    covariance += q * q.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver2(covariance);
  const Eigen::Vector2d major = solver2.eigenvectors().col(1);  // largest eigenvalue
  const Eigen::Vector3d x_axis = (major.x() * e1 + major.y() * e2).normalized();
  const Eigen::Vector3d y_axis = best.normal.cross(x_axis);
  Eigen::Vector2d low = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d high = -low;
  for (std::uint32_t i : inliers) {
    const Eigen::Vector3d d = points[i].cast<double>() - mean;
    const Eigen::Vector2d q(d.dot(x_axis), d.dot(y_axis));
    low = low.cwiseMin(q);
    high = high.cwiseMax(q);
  }
  const Eigen::Vector2d centre_2d = 0.5 * (low + high);
  const Eigen::Vector3d top_centre = mean + centre_2d.x() * x_axis + centre_2d.y() * y_axis;
  // Height: lowest point under the top's footprint.
  double depth = 0.0;
  for (const auto& p : points) {
    const Eigen::Vector3d d = p.cast<double>() - top_centre;
    const double u = d.dot(x_axis), v = d.dot(y_axis);
    if (std::abs(u) <= 0.5 * (high.x() - low.x()) + options.plane_threshold &&
        std::abs(v) <= 0.5 * (high.y() - low.y()) + options.plane_threshold) {
      depth = std::max(depth, -d.dot(best.normal));
    }
  }
  Eigen::Matrix3d rotation;
  rotation << x_axis, y_axis, best.normal;
  table.base_from_table = make_pose(rotation, top_centre);
  table.size = Eigen::Vector3d(high.x() - low.x(), high.y() - low.y(), depth);
  table.box_centre_base = top_centre - 0.5 * depth * best.normal;
  return table;
}

}  // namespace orslam::fusion
