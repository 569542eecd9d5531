#pragma once
// Camera poses in the robot-base frame (DESIGN.md "Frames and transforms"):
//   BASE camera: base_from_cam_base = Y^-1             (Y = cam_base_from_base)
//   OP camera:   base_from_cam_op(t) = T_kin(t)^-1 X^-1 (X = cam_op_from_op, T_kin = op_from_base)
// (with more cameras on a mount, each its own cam_from_mount in place of X or Y:
// camera_on_mount in io/rig.h).
// A point in camera c's own SLAM world maps to the base frame at time t by
//   base_from_world_c(t) = base_from_cam_c(t) * cam_c_from_world_c(t),
// both at the same t, since the robot base moves through the room.
// (The paper's Algorithm 2 swaps the camera names in its lines 7-8.)
#include <utility>
#include <vector>

#include "io/rig.h"

namespace orslam::fusion {

// cam_from_mount: Y for a BASE camera, X for an OP camera (or the camera's own pose).
Pose base_from_camera(Mount mount, const Pose& cam_from_mount, const Pose& op_from_base);

// T_kin(t) from kinematics.txt by interpolation; throws DegenerateInputError when t lies
// outside the recorded span by more than max_extrapolation seconds, or between two
// samples more than max_gap seconds apart (a hole in the log, over which the arm may
// have moved any way: interpolated, the OP camera's cloud would land off the table).
constexpr double kMaxKinematicsGap = 0.5;  // seconds
Pose op_from_base_at(const Trajectory& kinematics, double t, double max_extrapolation = 0.05,
                     double max_gap = kMaxKinematicsGap);

// The holes of a kinematics log: (from, to) of each pair of samples more than max_gap apart.
std::vector<std::pair<double, double>> kinematics_gaps(const Trajectory& kinematics, double max_gap = kMaxKinematicsGap);

// base_from_world_c(t) for a camera with SLAM pose world_from_cam(t).
Pose base_from_world(Mount mount, const Pose& cam_from_mount, const Pose& op_from_base, const Pose& world_from_cam);

}  // namespace orslam::fusion
