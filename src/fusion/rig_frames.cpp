#include "fusion/rig_frames.h"

#include <fmt/format.h>

#include "core/error.h"

namespace orslam::fusion {

Pose base_from_camera(Mount mount, const Pose& cam_from_mount, const Pose& op_from_base) {
  if (mount == Mount::base) return cam_from_mount.inverse();
  return op_from_base.inverse() * cam_from_mount.inverse();
}

Pose op_from_base_at(const Trajectory& kinematics, double t, double max_extrapolation, double max_gap) {
  const std::size_t after = first_pose_from(kinematics, t);
  if (after > 0 && after < kinematics.size() && kinematics[after].timestamp > t &&
      kinematics[after].timestamp - kinematics[after - 1].timestamp > max_gap) {
    throw DegenerateInputError(fmt::format("no kinematics at t = {:.6f} (the samples skip {:.3f} s, from {:.6f} to {:.6f})",
                                           t, kinematics[after].timestamp - kinematics[after - 1].timestamp,
                                           kinematics[after - 1].timestamp, kinematics[after].timestamp));
  }
  Pose op_from_base;
  if (!interpolate_pose(kinematics, t, op_from_base, max_extrapolation)) {
    throw DegenerateInputError(fmt::format("no kinematics at t = {:.6f} ({} samples{})", t, kinematics.size(),
                                           kinematics.empty() ? "" : fmt::format(", [{:.6f}, {:.6f}]", kinematics.front().timestamp,
                                                                                 kinematics.back().timestamp)));
  }
  return op_from_base;
}

std::vector<std::pair<double, double>> kinematics_gaps(const Trajectory& kinematics, double max_gap) {
  std::vector<std::pair<double, double>> gaps;
  for (std::size_t i = 1; i < kinematics.size(); ++i) {
    if (kinematics[i].timestamp - kinematics[i - 1].timestamp > max_gap) {
      gaps.emplace_back(kinematics[i - 1].timestamp, kinematics[i].timestamp);
    }
  }
  return gaps;
}

Pose base_from_world(Mount mount, const Pose& cam_from_mount, const Pose& op_from_base, const Pose& world_from_cam) {
  return base_from_camera(mount, cam_from_mount, op_from_base) * world_from_cam.inverse();
}

}  // namespace orslam::fusion
