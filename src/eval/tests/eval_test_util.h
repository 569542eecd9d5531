#pragma once
#include <random>

#include "io/trajectory.h"

namespace orslam::test {

// A smooth 3D trajectory with rotation, sampled at `rate` Hz.
inline Trajectory smooth_trajectory(std::size_t n, double rate = 30.0, double t0 = 1000.0) {
  Trajectory t;
  for (std::size_t i = 0; i < n; ++i) {
    const double s = static_cast<double>(i) / rate;
    Vector6d xi;
    xi << std::sin(s), 0.5 * std::cos(0.7 * s), 0.1 * s, 0.2 * std::sin(0.3 * s), 0.5 * s, 0.1;
    t.push_back({t0 + s, make_pose(so3_exp(xi.tail<3>()), xi.head<3>())});
  }
  return t;
}

// world2_from_world1 * trajectory (a change of the estimate's world frame).
inline Trajectory transformed(const Trajectory& in, const Pose& world2_from_world1) {
  Trajectory out = in;
  for (auto& p : out) p.pose = world2_from_world1 * p.pose;
  return out;
}

}  // namespace orslam::test
