#pragma once
// The patient side cart: a wheeled base on the floor, a telescoping column, a boom
// rotating about the column and an orienting platform (OP) at the boom's end, with
// the BASE camera on the column and the OP camera under the platform.
// Base frame: origin on the floor under the cart's centre, x forward, y left, z up.
#include <vector>

#include "geometry/se3.h"
#include "sim/mesh.h"

namespace orslam::sim {

struct RobotJoints {
  double column_height = 1.85;  // m, top of the column above the floor
  double boom_yaw = 0.0;        // rad, about the column (z)
  double platform_yaw = 0.0;    // rad, about the platform axis (z)
  double platform_pitch = 0.0;  // rad, about the platform's y axis
  double platform_roll = 0.0;   // rad, about the platform's x axis
};

// Geometry constants of the cart (metres).
struct RobotGeometry {
  double column_x = -0.10;  // column axis in base x
  double boom_length = 0.90;
  double platform_drop = 0.10;  // OP frame below the boom axis
};

// Forward kinematics T_kin = op_from_base (DESIGN.md).
Pose op_from_base(const RobotJoints& joints, const RobotGeometry& geometry = {});
Pose base_from_boom(const RobotJoints& joints, const RobotGeometry& geometry = {});

// Mounts: Y = cam_base_from_base, X = cam_op_from_op, and the tracker marker.
Pose cam_base_from_base();
Pose cam_op_from_op();
// The second camera of each mount (SimOptions::base_cameras, op_cameras).
Pose cam_base2_from_base();
Pose cam_op2_from_op();
Pose marker_from_base();

// Camera rotation camera_from_parent looking along `forward` (parent frame, z up):
// optical x right, y down, z forward, then rolled about the optical axis.
Eigen::Matrix3d look_rotation(const Eigen::Vector3d& forward, double roll);

// Planar base pose on the floor.
Pose planar_pose(double x, double y, double yaw);

// Meshes of the cart's parts, label patient_side_cart; materials given by the caller.
struct RobotMeshes {
  Mesh base;     // base frame
  Mesh column;   // moving column section, frame: base at the column top (translated by column_height)
  Mesh boom;     // boom frame (column top, rotated by boom_yaw)
  Mesh platform; // op frame
};
RobotMeshes make_robot_meshes(int body_material, int metal_material, int dark_material,
                              const RobotGeometry& geometry = {});

// World poses of the parts for the given base pose and joints.
struct RobotPartPoses {
  Pose world_from_base, world_from_column, world_from_boom, world_from_op;
};
RobotPartPoses robot_part_poses(const Pose& world_from_base, const RobotJoints& joints,
                                const RobotGeometry& geometry = {});

}  // namespace orslam::sim
