#include "recon/normals.h"

#include <algorithm>
#include <limits>
#include <vector>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "core/error.h"
#include "recon/knn_grid.h"

namespace orslam::recon {

void NormalOptions::validate() const {
  if (k < 2) throw ConfigError(fmt::format("normal estimation k = {} must be at least 2", k));
}

Eigen::Vector3f neighbourhood_normal(const Points& points, std::uint32_t centre, std::span<const std::uint32_t> neighbours) {
  Eigen::Vector3d mean = points[centre].cast<double>();
  for (std::uint32_t j : neighbours) mean += points[j].cast<double>();
  mean /= static_cast<double>(neighbours.size() + 1);
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  const auto accumulate = [&](std::uint32_t j) {
    const Eigen::Vector3d e = points[j].cast<double>() - mean;
    covariance += e * e.transpose();
  };
  accumulate(centre);
  for (std::uint32_t j : neighbours) accumulate(j);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  solver.computeDirect(covariance);  // closed form for 3x3, several times faster than the iterative solver
  return solver.eigenvectors().col(0).cast<float>();  // eigenvalues ascending
}

Eigen::Vector3f nearest_neighbourhood_normal(const Points& points, std::uint32_t centre,
                                             std::span<const std::uint32_t> neighbours,
                                             std::span<const float> squared_distances, std::size_t count) {
  // The count-th smallest squared distance; the nearest count are those below it plus
  // enough of those equal to it.
  float limit = std::numeric_limits<float>::infinity();
  if (count < neighbours.size()) {
    thread_local std::vector<float> sorted;
    sorted.assign(squared_distances.begin(), squared_distances.end());
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(count - 1), sorted.end());
    limit = sorted[count - 1];
  }
  // Covariance of the centre and the chosen neighbours, in offsets from the centre
  // (a few centimetres: float keeps the precision).
  const Eigen::Vector3f& c = points[centre];
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  Eigen::Matrix3f outer = Eigen::Matrix3f::Zero();
  std::size_t taken = 0;
  const auto take = [&](std::uint32_t j) {
    const Eigen::Vector3f e = points[j] - c;
    sum += e;
    outer.noalias() += e * e.transpose();
    ++taken;
  };
  for (std::size_t q = 0; q < neighbours.size() && taken < count; ++q) {
    if (squared_distances[q] < limit) take(neighbours[q]);
  }
  for (std::size_t q = 0; q < neighbours.size() && taken < count; ++q) {
    if (squared_distances[q] == limit) take(neighbours[q]);  // ties at the count-th distance
  }
  const double n = static_cast<double>(taken + 1);  // the centre is one of them (offset 0)
  const Eigen::Vector3d mean = sum.cast<double>() / n;
  const Eigen::Matrix3d covariance = outer.cast<double>() / n - mean * mean.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  solver.computeDirect(covariance);
  return solver.eigenvectors().col(0).cast<float>();  // eigenvalues ascending
}

Normals estimate_normals(const Points& points, const NormalOptions& options) {
  options.validate();
  Normals normals(points.size(), Eigen::Vector3f::UnitZ());
  for_each_knn(points, static_cast<std::size_t>(options.k),
               [&](std::uint32_t i, std::span<const std::uint32_t> neighbours, std::span<const float>) {
                 if (neighbours.size() < 2) return;
                 Eigen::Vector3f n = neighbourhood_normal(points, i, neighbours);
                 if (options.viewpoint && n.dot(*options.viewpoint - points[i]) < 0.0f) n = -n;
                 normals[i] = n;
               });
  return normals;
}

}  // namespace orslam::recon
