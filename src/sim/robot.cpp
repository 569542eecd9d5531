#include "sim/robot.h"

#include <cmath>

#include "io/rig.h"

namespace orslam::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

// A camera at `position` (parent frame, z up) looking `pitch` down and `yaw` left of x.
Pose mounted_camera(const Eigen::Vector3d& position, double pitch, double yaw, double roll) {
  const Eigen::Vector3d forward(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), -std::sin(pitch));
  Pose cam_from_parent = Pose::Identity();
  cam_from_parent.linear() = look_rotation(forward, roll);
  cam_from_parent.translation() = -cam_from_parent.linear() * position;
  return cam_from_parent;
}

}  // namespace

Pose base_from_boom(const RobotJoints& j, const RobotGeometry& g) {
  return translation_pose(g.column_x, 0, j.column_height) * rotation_pose(Eigen::Vector3d::UnitZ(), j.boom_yaw);
}

Pose op_from_base(const RobotJoints& j, const RobotGeometry& g) {
  const Pose boom_from_op = translation_pose(g.boom_length, 0, -g.platform_drop) *
                            rotation_pose(Eigen::Vector3d::UnitZ(), j.platform_yaw) *
                            rotation_pose(Eigen::Vector3d::UnitY(), j.platform_pitch) *
                            rotation_pose(Eigen::Vector3d::UnitX(), j.platform_roll);
  return (base_from_boom(j, g) * boom_from_op).inverse();
}

Eigen::Matrix3d look_rotation(const Eigen::Vector3d& forward, double roll) {
  const Eigen::Vector3d f = forward.normalized();
  const Eigen::Vector3d right = f.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d down = f.cross(right);
  Eigen::Matrix3d parent_from_cam;
  parent_from_cam << right, down, f;
  parent_from_cam = parent_from_cam * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return parent_from_cam.transpose();
}

Pose planar_pose(double x, double y, double yaw) {
  return translation_pose(x, y, 0) * rotation_pose(Eigen::Vector3d::UnitZ(), yaw);
}

// BASE camera on the front of the column, 1.15 m up, pitched 17 deg down, a few
// degrees of yaw and roll as a real bracket would have.
Pose cam_base_from_base() { return mounted_camera({0.28, -0.06, 1.15}, 17 * kDeg, -3 * kDeg, 1.5 * kDeg); }

// OP camera under the front of the platform looking forward and 48 deg down.
Pose cam_op_from_op() { return mounted_camera({0.14, 0.03, -0.09}, 48 * kDeg, 4 * kDeg, -2.5 * kDeg); }

// Second BASE camera: higher, on the column's left side, turned a little to the right.
Pose cam_base2_from_base() { return mounted_camera({0.22, 0.20, 1.40}, 26 * kDeg, -14 * kDeg, -1.0 * kDeg); }

// Second OP camera: on the platform's right edge, looking farther ahead and to the left.
Pose cam_op2_from_op() { return mounted_camera({0.10, -0.16, -0.08}, 36 * kDeg, 18 * kDeg, 2.0 * kDeg); }

// Optical-tracker marker on the back of the cart.
Pose marker_from_base() {
  const Pose base_from_marker = translation_pose(-0.36, 0.21, 0.97) * rotation_pose(Eigen::Vector3d::UnitZ(), 0.2) *
                                rotation_pose(Eigen::Vector3d::UnitX(), 0.1);
  return base_from_marker.inverse();
}

RobotMeshes make_robot_meshes(int body_material, int metal_material, int dark_material, const RobotGeometry& g) {
  RobotMeshes m;
  const int label = kPatientSideCart;
  add_box(m.base, translation_pose(0, 0, 0.2), {0.8, 0.6, 0.2}, body_material, label, 0.5);
  for (int k = 0; k < 4; ++k) {  // wheels
    const double x = k % 2 ? 0.3 : -0.3, y = k / 2 ? 0.24 : -0.24;
    add_cylinder(m.base, translation_pose(x, y + 0.03, 0.07) * rotation_pose(Eigen::Vector3d::UnitX(), M_PI / 2), 0.07, 0.06, 10,
                 dark_material, label);
  }
  add_box(m.base, translation_pose(g.column_x, 0, 0.3 + 0.45), {0.24, 0.24, 0.9}, body_material, label, 0.5);
  // Telescoping section: 0.7 m long, ending at the column top.
  add_box(m.column, translation_pose(0, 0, -0.35), {0.17, 0.17, 0.7}, metal_material, label, 0.5);
  add_box(m.boom, translation_pose(g.boom_length / 2, 0, 0), {g.boom_length + 0.2, 0.16, 0.12}, body_material, label, 0.5);
  add_cylinder(m.platform, translation_pose(0, 0, -0.04), 0.18, 0.08, 16, dark_material, label);
  return m;
}

RobotPartPoses robot_part_poses(const Pose& world_from_base, const RobotJoints& joints, const RobotGeometry& g) {
  RobotPartPoses p;
  p.world_from_base = world_from_base;
  p.world_from_column = world_from_base * translation_pose(g.column_x, 0, joints.column_height);
  p.world_from_boom = world_from_base * base_from_boom(joints, g);
  p.world_from_op = world_from_base * op_from_base(joints, g).inverse();
  return p;
}

}  // namespace orslam::sim
