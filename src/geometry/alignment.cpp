#include "geometry/alignment.h"

#include <Eigen/SVD>
#include <fmt/format.h>

#include "core/error.h"

namespace orslam {

Sim3 align_umeyama(const Eigen::Matrix3Xd& src, const Eigen::Matrix3Xd& dst, bool estimate_scale) {
  const Eigen::Index n = src.cols();
  if (n != dst.cols()) throw DegenerateInputError(fmt::format("alignment: {} vs {} points", n, dst.cols()));
  if (n < 3) throw DegenerateInputError(fmt::format("alignment needs at least 3 point pairs, got {}", n));
  const Eigen::Vector3d src_mean = src.rowwise().mean();
  const Eigen::Vector3d dst_mean = dst.rowwise().mean();
  const Eigen::Matrix3Xd src_c = src.colwise() - src_mean;
  const Eigen::Matrix3Xd dst_c = dst.colwise() - dst_mean;
  const double src_var = src_c.squaredNorm() / static_cast<double>(n);
  if (src_var <= 0.0) throw DegenerateInputError("alignment: all source points are identical");

  // Cross-covariance (Umeyama eq. 38) and its SVD; D fixes reflections (eq. 39).
  const Eigen::Matrix3d sigma = dst_c * src_c.transpose() / static_cast<double>(n);
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(sigma, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Vector3d d = Eigen::Vector3d::Ones();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) d.z() = -1.0;

  Sim3 out;
  out.rotation = svd.matrixU() * d.asDiagonal() * svd.matrixV().transpose();
  out.scale = estimate_scale ? svd.singularValues().dot(d) / src_var : 1.0;  // eq. 42
  out.translation = dst_mean - out.scale * out.rotation * src_mean;            // eq. 41
  return out;
}

}  // namespace orslam
