#pragma once
// SE(3)/SO(3) helpers. Poses are Eigen::Isometry3d named a_from_b
// (p_a = a_from_b * p_b, DESIGN.md "Frames and transforms").
// Tangent vectors are ordered [translation; rotation] (rho, phi).
#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace orslam {

using Pose = Eigen::Isometry3d;
using Vector6d = Eigen::Matrix<double, 6, 1>;

// Skew-symmetric matrix [v]x with [v]x w = v x w.
Eigen::Matrix3d skew(const Eigen::Vector3d& v);

// SO(3) exponential / logarithm (rotation vector, radians). log is accurate near 0 and pi.
Eigen::Matrix3d so3_exp(const Eigen::Vector3d& phi);
Eigen::Vector3d so3_log(const Eigen::Matrix3d& rotation);

// Left Jacobian of SO(3), used by the SE(3) exponential.
Eigen::Matrix3d so3_left_jacobian(const Eigen::Vector3d& phi);

// SE(3) exponential / logarithm; xi = [rho; phi].
Pose se3_exp(const Vector6d& xi);
Vector6d se3_log(const Pose& pose);

// Rotation angle in radians in [0, pi], numerically stable for small angles.
double rotation_angle(const Eigen::Matrix3d& rotation);

// How far apart two poses of one camera are (both cam_from_world): the distance between
// the camera centres (metres; the translations themselves mix in the rotation) and the
// angle of the relative rotation (radians).
struct CameraPoseChange {
  double centre_distance = 0.0;
  double angle = 0.0;
};
CameraPoseChange camera_pose_change(const Pose& cam_from_world_a, const Pose& cam_from_world_b);

// Geodesic interpolation: s = 0 gives a, s = 1 gives b (slerp for rotation, lerp for translation).
Pose interpolate(const Pose& a, const Pose& b, double s);

// Builds a pose from translation and unit quaternion (normalized here).
Pose pose_from_tq(const Eigen::Vector3d& t, const Eigen::Quaterniond& q);
Pose pose_from_tq(double tx, double ty, double tz, double qx, double qy, double qz, double qw);
// [tx, ty, tz, qx, qy, qz, qw], the TUM and rig.yaml order, with qw >= 0.
std::array<double, 7> pose_to_tq(const Pose& pose);
Pose pose_from_array(const std::array<double, 7>& tq);

// Closest rotation matrix to m in the Frobenius norm (SVD), det = +1.
Eigen::Matrix3d orthonormalize(const Eigen::Matrix3d& m);

// Pose from rotation R and translation t.
Pose make_pose(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation);
// A pure translation, and a pure rotation by angle (radians) about a unit axis.
Pose translation_pose(double x, double y, double z);
Pose rotation_pose(const Eigen::Vector3d& axis, double angle);

}  // namespace orslam
