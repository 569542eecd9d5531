#include "fusion/rig_frames.h"

#include <fmt/format.h>

#include "core/error.h"

namespace orslam::fusion {

Pose base_from_camera(Mount mount, const RigExtrinsics& calibration, const Pose& op_from_base) {
  if (mount == Mount::base) {
    if (!calibration.Y_cam_base_from_base) throw ConfigError("fusion needs Y (cam_base_from_base) for the BASE camera");
    return calibration.Y_cam_base_from_base->inverse();
  }
  if (!calibration.X_cam_op_from_op) throw ConfigError("fusion needs X (cam_op_from_op) for the OP camera");
  return op_from_base.inverse() * calibration.X_cam_op_from_op->inverse();
}

Pose op_from_base_at(const Trajectory& kinematics, double t, double max_extrapolation) {
  Pose op_from_base;
  if (!interpolate_pose(kinematics, t, op_from_base, max_extrapolation)) {
    throw DegenerateInputError(fmt::format("no kinematics at t = {:.6f} ({} samples{})", t, kinematics.size(),
                                           kinematics.empty() ? "" : fmt::format(", [{:.6f}, {:.6f}]", kinematics.front().timestamp,
                                                                                 kinematics.back().timestamp)));
  }
  return op_from_base;
}

Pose base_from_world(Mount mount, const RigExtrinsics& calibration, const Pose& op_from_base, const Pose& world_from_cam) {
  return base_from_camera(mount, calibration, op_from_base) * world_from_cam.inverse();
}

}  // namespace orslam::fusion
