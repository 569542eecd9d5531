#include "recon/normals.h"

#include <algorithm>
#include <vector>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "core/error.h"
#include "recon/knn_grid.h"

namespace orslam::recon {

void NormalOptions::validate() const {
  if (k < 2) throw ConfigError(fmt::format("normal estimation k = {} must be at least 2", k));
}

namespace {

// Covariance of a neighbourhood accumulated in one pass of offsets from its centre
// point (a few centimetres: float keeps the precision); the normal is the eigenvector
// of its smallest eigenvalue.
class NeighbourhoodCovariance {
 public:
  explicit NeighbourhoodCovariance(const Eigen::Vector3f& centre) : centre_(centre) {}
  void add(const Eigen::Vector3f& p) {
    const Eigen::Vector3f e = p - centre_;
    sum_ += e;
    outer_.noalias() += e * e.transpose();
    ++count_;
  }
  std::size_t count() const { return count_; }
  Eigen::Vector3f normal() const {
    const double n = static_cast<double>(count_ + 1);  // the centre is one of the points (offset 0)
    const Eigen::Vector3d mean = sum_.cast<double>() / n;
    const Eigen::Matrix3d covariance = outer_.cast<double>() / n - mean * mean.transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
    solver.computeDirect(covariance);  // closed form for 3x3, several times faster than the iterative solver
    return solver.eigenvectors().col(0).cast<float>();  // eigenvalues ascending
  }

 private:
  Eigen::Vector3f centre_;
  Eigen::Vector3f sum_ = Eigen::Vector3f::Zero();
  Eigen::Matrix3f outer_ = Eigen::Matrix3f::Zero();
  std::size_t count_ = 0;
};

}  // namespace

Eigen::Vector3f neighbourhood_normal(const Points& points, std::uint32_t centre, std::span<const std::uint32_t> neighbours) {
  NeighbourhoodCovariance covariance(points[centre]);
  for (std::uint32_t j : neighbours) covariance.add(points[j]);
  return covariance.normal();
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
