#include "geometry/se3.h"

#include <cmath>

#include <Eigen/LU>
#include <Eigen/SVD>

namespace orslam {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

Eigen::Matrix3d so3_exp(const Eigen::Vector3d& phi) {
  const double angle = phi.norm();
  if (angle < 1e-12) return Eigen::Matrix3d::Identity() + skew(phi);
  return Eigen::AngleAxisd(angle, phi / angle).toRotationMatrix();
}

Eigen::Vector3d so3_log(const Eigen::Matrix3d& rotation) {
  // Through the quaternion: stable near 0 and near pi, unlike acos of the trace.
  Eigen::Quaterniond q(rotation);
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const double sin_half = q.vec().norm();
  if (sin_half < 1e-12) return 2.0 * q.vec();
  const double angle = 2.0 * std::atan2(sin_half, q.w());
  return q.vec() * (angle / sin_half);
}

Eigen::Matrix3d so3_left_jacobian(const Eigen::Vector3d& phi) {
  const double angle = phi.norm();
  const Eigen::Matrix3d k = skew(phi);
  if (angle < 1e-6) return Eigen::Matrix3d::Identity() + 0.5 * k + k * k / 6.0;
  const double a2 = angle * angle;
  return Eigen::Matrix3d::Identity() + (1.0 - std::cos(angle)) / a2 * k +
         (angle - std::sin(angle)) / (a2 * angle) * k * k;
}

Pose se3_exp(const Vector6d& xi) {
  const Eigen::Vector3d rho = xi.head<3>();
  const Eigen::Vector3d phi = xi.tail<3>();
  return make_pose(so3_exp(phi), so3_left_jacobian(phi) * rho);
}

Vector6d se3_log(const Pose& pose) {
  const Eigen::Vector3d phi = so3_log(pose.linear());
  Vector6d xi;
  xi.head<3>() = so3_left_jacobian(phi).inverse() * pose.translation();
  xi.tail<3>() = phi;
  return xi;
}

double rotation_angle(const Eigen::Matrix3d& rotation) {
  // atan2(|axis * sin|, cos): full precision at small angles.
  const Eigen::Vector3d s(rotation(2, 1) - rotation(1, 2), rotation(0, 2) - rotation(2, 0),
                          rotation(1, 0) - rotation(0, 1));
  const double c = (rotation.trace() - 1.0) * 0.5;
  return std::atan2(0.5 * s.norm(), c);
}

Pose interpolate(const Pose& a, const Pose& b, double s) {
  const Eigen::Quaterniond qa(a.linear());
  const Eigen::Quaterniond qb(b.linear());
  return make_pose(qa.slerp(s, qb).toRotationMatrix(),
                   (1.0 - s) * a.translation() + s * b.translation());
}

Pose pose_from_tq(const Eigen::Vector3d& t, const Eigen::Quaterniond& q) {
  return make_pose(q.normalized().toRotationMatrix(), t);
}

Pose pose_from_tq(double tx, double ty, double tz, double qx, double qy, double qz, double qw) {
  return pose_from_tq(Eigen::Vector3d(tx, ty, tz), Eigen::Quaterniond(qw, qx, qy, qz));
}

std::array<double, 7> pose_to_tq(const Pose& pose) {
  Eigen::Quaterniond q(pose.linear());
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const Eigen::Vector3d t = pose.translation();
  return {t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()};
}

Pose pose_from_array(const std::array<double, 7>& tq) {
  return pose_from_tq(tq[0], tq[1], tq[2], tq[3], tq[4], tq[5], tq[6]);
}

Eigen::Matrix3d orthonormalize(const Eigen::Matrix3d& m) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0) d(2, 2) = -1.0;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

Pose make_pose(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation) {
  Pose pose = Pose::Identity();
  pose.linear() = rotation;
  pose.translation() = translation;
  return pose;
}

CameraPoseChange camera_pose_change(const Pose& cam_from_world_a, const Pose& cam_from_world_b) {
  return {(cam_from_world_a.inverse().translation() - cam_from_world_b.inverse().translation()).norm(),
          rotation_angle((cam_from_world_a * cam_from_world_b.inverse()).rotation())};
}

Pose translation_pose(double x, double y, double z) {
  return make_pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(x, y, z));
}

Pose rotation_pose(const Eigen::Vector3d& axis, double angle) {
  return make_pose(Eigen::AngleAxisd(angle, axis).toRotationMatrix(), Eigen::Vector3d::Zero());
}

}  // namespace orslam
