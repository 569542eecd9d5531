#include "geometry/camera.h"

#include <cmath>

#include <Eigen/LU>
#include <fmt/format.h>

#include "core/error.h"

namespace orslam {

void PinholeCamera::validate() const {
  if (width <= 0 || height <= 0) throw ConfigError(fmt::format("camera size {}x{} must be positive", width, height));
  if (!(fx > 0.0) || !(fy > 0.0) || !std::isfinite(fx) || !std::isfinite(fy)) {
    throw ConfigError(fmt::format("camera focal lengths fx={} fy={} must be positive", fx, fy));
  }
  if (!std::isfinite(cx) || !std::isfinite(cy)) {
    throw ConfigError(fmt::format("camera principal point cx={} cy={} must be finite", cx, cy));
  }
  const std::size_t n = distortion.size();
  if (n != 0 && n != 4 && n != 5 && n != 8) {
    throw ConfigError(fmt::format("camera distortion has {} coefficients; expected 0, 4, 5 or 8", n));
  }
}

bool PinholeCamera::has_distortion() const {
  for (double d : distortion) {
    if (d != 0.0) return true;
  }
  return false;
}

Eigen::Matrix3d PinholeCamera::K() const {
  Eigen::Matrix3d k;
  k << fx, 0.0, cx, 0.0, fy, cy, 0.0, 0.0, 1.0;
  return k;
}

Eigen::Vector2d PinholeCamera::distort(const Eigen::Vector2d& xn) const {
  if (distortion.empty()) return xn;
  const auto coeff = [&](std::size_t i) { return i < distortion.size() ? distortion[i] : 0.0; };
  const double k1 = coeff(0), k2 = coeff(1), p1 = coeff(2), p2 = coeff(3), k3 = coeff(4);
  const double k4 = coeff(5), k5 = coeff(6), k6 = coeff(7);
  const double x = xn.x(), y = xn.y();
  const double r2 = x * x + y * y, r4 = r2 * r2, r6 = r4 * r2;
  const double radial = (1.0 + k1 * r2 + k2 * r4 + k3 * r6) / (1.0 + k4 * r2 + k5 * r4 + k6 * r6);
  return {x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x),
          y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y};
}

Eigen::Vector2d PinholeCamera::undistort(const Eigen::Vector2d& xd) const {
  if (!has_distortion()) return xd;
  // Gauss-Newton on distort(x) = xd with a numerical Jacobian; a few steps reach 1e-12.
  Eigen::Vector2d x = xd;
  for (int iteration = 0; iteration < 20; ++iteration) {
    const Eigen::Vector2d residual = distort(x) - xd;
    if (residual.squaredNorm() < 1e-24) break;
    constexpr double h = 1e-7;
    Eigen::Matrix2d jacobian;
    jacobian.col(0) = (distort(x + Eigen::Vector2d(h, 0.0)) - distort(x - Eigen::Vector2d(h, 0.0))) / (2.0 * h);
    jacobian.col(1) = (distort(x + Eigen::Vector2d(0.0, h)) - distort(x - Eigen::Vector2d(0.0, h))) / (2.0 * h);
    x -= jacobian.inverse() * residual;
  }
  return x;
}

Eigen::Vector2d PinholeCamera::project(const Eigen::Vector3d& p) const {
  const Eigen::Vector2d xd = distort(Eigen::Vector2d(p.x() / p.z(), p.y() / p.z()));
  return {fx * xd.x() + cx, fy * xd.y() + cy};
}

Eigen::Vector2d PinholeCamera::project_ideal(const Eigen::Vector3d& p) const {
  return {fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy};
}

Eigen::Vector3d PinholeCamera::back_project(const Eigen::Vector2d& pixel, double depth) const {
  const Eigen::Vector2d xn = undistort(Eigen::Vector2d((pixel.x() - cx) / fx, (pixel.y() - cy) / fy));
  return {xn.x() * depth, xn.y() * depth, depth};
}

Eigen::Vector2d PinholeCamera::undistort_pixel(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector2d xn = undistort(Eigen::Vector2d((pixel.x() - cx) / fx, (pixel.y() - cy) / fy));
  return {fx * xn.x() + cx, fy * xn.y() + cy};
}

bool PinholeCamera::in_image(const Eigen::Vector2d& pixel, double margin) const {
  return pixel.x() >= margin && pixel.y() >= margin && pixel.x() <= width - 1 - margin &&
         pixel.y() <= height - 1 - margin;
}

PinholeCamera PinholeCamera::scaled(int new_width, int new_height) const {
  PinholeCamera out = *this;
  const double sx = static_cast<double>(new_width) / width;
  const double sy = static_cast<double>(new_height) / height;
  out.width = new_width;
  out.height = new_height;
  out.fx *= sx;
  out.fy *= sy;
  // Pixel centres: continuous coordinate u maps to (u + 0.5) * s - 0.5.
  out.cx = (cx + 0.5) * sx - 0.5;
  out.cy = (cy + 0.5) * sy - 0.5;
  return out;
}

}  // namespace orslam
