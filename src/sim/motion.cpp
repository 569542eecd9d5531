#include "sim/motion.h"

#include <algorithm>
#include <cmath>

namespace orslam::sim {
namespace {

double smoothstep(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * (3 - 2 * s);
}

}  // namespace

RobotMotion RobotMotion::docking(double dock_duration) {
  RobotMotion m;
  m.docking_ = true;
  m.dock_duration_ = dock_duration;
  return m;
}

RobotMotion RobotMotion::loop(double duration) {
  RobotMotion m;
  m.docking_ = true;  // same joint motion
  m.loop_ = true;
  m.loop_duration_ = duration;
  return m;
}

RobotMotion RobotMotion::through_configurations(const Pose& world_from_base, std::vector<RobotJoints> configurations,
                                                double period) {
  RobotMotion m;
  m.docking_ = false;
  m.fixed_base_ = world_from_base;
  m.configurations_ = std::move(configurations);
  m.period_ = period;
  return m;
}

Pose RobotMotion::world_from_base(double t) const {
  if (!docking_) return fixed_base_;
  if (loop_) {
    // The docking end pose (below), turned by an eased revolution and 60 degrees more,
    // so the cameras pass their first view again for a while.
    const double yaw = (90.0 + 420.0 * smoothstep(t / loop_duration_)) * M_PI / 180.0;
    return planar_pose(3.8, 1.4, yaw);
  }
  // Quadratic Bezier from the door side of the room to the docking pose beside
  // the table, eased so the cart starts and stops gently (< 0.3 m/s).
  const double s = smoothstep(t / dock_duration_);
  const Eigen::Vector2d p0(2.6, 0.6), pc(3.3, 0.75), p1(3.8, 1.4);
  const Eigen::Vector2d p = (1 - s) * (1 - s) * p0 + 2 * s * (1 - s) * pc + s * s * p1;
  const double yaw = (60.0 + 30.0 * s) * M_PI / 180.0;
  return planar_pose(p.x(), p.y(), yaw);
}

RobotJoints RobotMotion::joints(double t) const {
  if (docking_) {
    RobotJoints j;
    const double w = 2 * M_PI;
    j.column_height = 1.85 + 0.06 * std::sin(w * t / 11 + 0.3);
    j.boom_yaw = 0.15 * std::sin(w * t / 13);
    j.platform_yaw = 0.18 * std::sin(w * t / 9 + 1.0);
    j.platform_pitch = 0.06 * std::sin(w * t / 7);
    j.platform_roll = 0.05 * std::sin(w * t / 8 + 2.0);
    return j;
  }
  const double x = std::max(0.0, t / period_);
  const auto k = static_cast<std::size_t>(std::floor(x));
  if (k + 1 >= configurations_.size()) return configurations_.back();
  const double s = smoothstep((x - static_cast<double>(k)) * 2.0 - 0.5);  // hold half a period at each configuration
  const RobotJoints& a = configurations_[k];
  const RobotJoints& b = configurations_[k + 1];
  RobotJoints j;
  j.column_height = a.column_height + s * (b.column_height - a.column_height);
  j.boom_yaw = a.boom_yaw + s * (b.boom_yaw - a.boom_yaw);
  j.platform_yaw = a.platform_yaw + s * (b.platform_yaw - a.platform_yaw);
  j.platform_pitch = a.platform_pitch + s * (b.platform_pitch - a.platform_pitch);
  j.platform_roll = a.platform_roll + s * (b.platform_roll - a.platform_roll);
  return j;
}

}  // namespace orslam::sim
