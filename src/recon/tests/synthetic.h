#pragma once
// Synthetic scenes with known answers for the recon tests: random clouds, an
// axis-aligned box rendered into a depth image by ray casting.
#include <cmath>
#include <limits>
#include <random>

#include <opencv2/core.hpp>

#include "geometry/camera.h"
#include "recon/point_cloud.h"
#include "geometry/testing/vga_camera.h"

namespace orslam::recon::testing {

inline Points random_cloud(std::size_t n, unsigned seed, float extent = 1.0f) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-extent, extent);
  Points points(n);
  for (auto& p : points) p = Eigen::Vector3f(u(rng), u(rng), u(rng));
  return points;
}

struct Box {
  Eigen::Vector3d low, high;
  // Distance from p to the box surface.
  double surface_distance(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d outside = (low - p).cwiseMax(p - high).cwiseMax(0.0);
    if (outside.squaredNorm() > 0.0) return outside.norm();
    return std::min((p - low).minCoeff(), (high - p).minCoeff());
  }
  // Ray o + s d, s > 0: nearest hit distance s, or infinity (slab method).
  double intersect(const Eigen::Vector3d& o, const Eigen::Vector3d& d) const {
    double near = 0.0, far = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) {
      if (std::abs(d[a]) < 1e-12) {
        if (o[a] < low[a] || o[a] > high[a]) return std::numeric_limits<double>::infinity();
        continue;
      }
      double s0 = (low[a] - o[a]) / d[a], s1 = (high[a] - o[a]) / d[a];
      if (s0 > s1) std::swap(s0, s1);
      near = std::max(near, s0);
      far = std::min(far, s1);
    }
    return near <= far && near > 0.0 ? near : std::numeric_limits<double>::infinity();
  }
};

using orslam::test::vga_camera;

// Depth (CV_16UC1 mm) and mask (255 on the box) of a box seen by camera at world_from_cam.
inline void render_box(const Box& box, const PinholeCamera& camera, const Pose& world_from_cam, cv::Mat& depth,
                       cv::Mat& mask) {
  depth = cv::Mat::zeros(camera.height, camera.width, CV_16UC1);
  mask = cv::Mat::zeros(camera.height, camera.width, CV_8UC1);
  const Eigen::Vector3d origin = world_from_cam.translation();
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      const Eigen::Vector3d ray_cam = camera.back_project(Eigen::Vector2d(u, v), 1.0);
      const double s = box.intersect(origin, world_from_cam.rotation() * ray_cam);
      if (!std::isfinite(s)) continue;
      depth.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(std::lround(s * 1000.0));  // z = s for a unit-z ray
      mask.at<std::uint8_t>(v, u) = 255;
    }
  }
}

// world_from_cam of a camera at eye looking at target (y of the camera ~ -up).
inline Pose look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up) {
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = z.cross(up).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d rotation;
  rotation << x, y, z;
  return make_pose(rotation, eye);
}

}  // namespace orslam::recon::testing
