#pragma once
// Points on the faces of an axis-aligned box (in the box's own frame) for the fusion tests.
#include <algorithm>
#include <cmath>
#include <random>

#include "recon/point_cloud.h"

namespace orslam::fusion::testing {

enum Face : unsigned { kTop = 1, kMinusX = 2, kPlusX = 4, kMinusY = 8, kPlusY = 16 };

// Box [-l/2, l/2] x [-w/2, w/2] x [-h, 0] (top face at z = 0), faces sampled on a grid.
inline recon::Points box_faces(double l, double w, double h, unsigned faces, double spacing, float noise = 0.0f,
                               unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> n(0.0f, noise);
  recon::Points points;
  const auto add = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3f q = p.cast<float>();
    points.push_back(noise > 0.0f ? Eigen::Vector3f(q + Eigen::Vector3f(n(rng), n(rng), n(rng))) : q);
  };
  for (double a = -l / 2; a <= l / 2; a += spacing) {
    for (double b = -w / 2; b <= w / 2; b += spacing) {
      if (faces & kTop) add({a, b, 0.0});
    }
    for (double z = -h; z < 0.0; z += spacing) {
      if (faces & kMinusY) add({a, -w / 2, z});
      if (faces & kPlusY) add({a, w / 2, z});
    }
  }
  for (double b = -w / 2; b <= w / 2; b += spacing) {
    for (double z = -h; z < 0.0; z += spacing) {
      if (faces & kMinusX) add({-l / 2, b, z});
      if (faces & kPlusX) add({l / 2, b, z});
    }
  }
  return points;
}

// Distance to the surface of that box.
inline double box_distance(const Eigen::Vector3d& p, double l, double w, double h) {
  const Eigen::Vector3d low(-l / 2, -w / 2, -h), high(l / 2, w / 2, 0.0);
  const Eigen::Vector3d outside = (low - p).cwiseMax(p - high).cwiseMax(0.0);
  if (outside.squaredNorm() > 0.0) return outside.norm();
  return std::min((p - low).minCoeff(), (high - p).minCoeff());
}

// The outward normal of the box's face nearest to p (a point of box_faces).
inline Eigen::Vector3f box_normal(const Eigen::Vector3f& p, double l, double w, double h) {
  const float to_face[5] = {std::abs(p.z()), std::abs(p.x() + static_cast<float>(l / 2)), std::abs(p.x() - static_cast<float>(l / 2)),
                            std::abs(p.y() + static_cast<float>(w / 2)), std::abs(p.y() - static_cast<float>(w / 2))};
  const Eigen::Vector3f normals[5] = {Eigen::Vector3f::UnitZ(), -Eigen::Vector3f::UnitX(), Eigen::Vector3f::UnitX(),
                                      -Eigen::Vector3f::UnitY(), Eigen::Vector3f::UnitY()};
  (void)h;  // the bottom is open
  return normals[std::min_element(to_face, to_face + 5) - to_face];
}

}  // namespace orslam::fusion::testing
