#pragma once
// Pinhole camera with OpenCV-order lens distortion:
//   0 coefficients: none; 4/5: k1 k2 p1 p2 [k3]; 8: k1 k2 p1 p2 k3 k4 k5 k6
//   (the rational model the Azure Kinect reports).
// Camera frame: x right, y down, z forward (optical centre).
#include <vector>

#include <Eigen/Core>

namespace orslam {

struct PinholeCamera {
  int width = 0;
  int height = 0;
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;
  std::vector<double> distortion;  // OpenCV order, 0, 4, 5 or 8 entries

  // Throws ConfigError on non-positive size/focal length or a bad coefficient count.
  void validate() const;
  bool has_distortion() const;

  Eigen::Matrix3d K() const;

  // Normalized image coordinates (x/z, y/z) through the distortion model, and back
  // (iterative inverse, converges for the distortion of real lenses).
  Eigen::Vector2d distort(const Eigen::Vector2d& normalized) const;
  Eigen::Vector2d undistort(const Eigen::Vector2d& distorted_normalized) const;

  // Point in the camera frame -> distorted pixel. z must be > 0.
  Eigen::Vector2d project(const Eigen::Vector3d& point_cam) const;
  // Point -> pixel of the ideal (undistorted) pinhole with the same K.
  Eigen::Vector2d project_ideal(const Eigen::Vector3d& point_cam) const;
  // Distorted pixel + depth along z -> point in the camera frame.
  Eigen::Vector3d back_project(const Eigen::Vector2d& pixel, double depth) const;
  // Distorted pixel -> ideal (undistorted) pixel.
  Eigen::Vector2d undistort_pixel(const Eigen::Vector2d& pixel) const;

  bool in_image(const Eigen::Vector2d& pixel, double margin = 0.0) const;

  // The same camera at another resolution (intrinsics scaled, distortion kept).
  PinholeCamera scaled(int new_width, int new_height) const;
};

}  // namespace orslam
