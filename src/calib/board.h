#pragma once
// Checkerboard targets: detection with sub-pixel corners and the board pose by PnP.
// Board frame: origin at the first inner corner, x along a row of corners, y along
// a column, z into the board (so the camera sees it with z > 0), metres.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "geometry/camera.h"
#include "geometry/se3.h"

namespace orslam::calib {

struct BoardSpec {
  int cols = 9;            // inner corners per row (OpenCV patternSize.width)
  int rows = 6;            // inner corners per column (patternSize.height)
  double square = 0.025;   // square side, metres

  void validate() const;   // ConfigError on fewer than 2x2 corners or a non-positive square
  int corner_count() const { return cols * rows; }
  // Corner k at (k % cols, k / cols) * square, z = 0: OpenCV's detection order.
  std::vector<Eigen::Vector3d> object_points() const;
};

// "9x6" -> cols 9, rows 6 (columns first, like OpenCV's patternSize); ConfigError otherwise.
BoardSpec parse_board_size(const std::string& text, double square);

// Detected inner corners in the order of object_points(), or nullopt when the board
// is not found. When cols + rows is odd the board is not 180-degree symmetric and the
// order is made canonical: the square diagonally outside the first corner is the dark
// one, so that every capture gives the same board frame.
std::optional<std::vector<Eigen::Vector2d>> detect_board(const cv::Mat& gray, const BoardSpec& board);

struct BoardPose {
  Pose cam_from_board;
  double rms_px = 0.0;               // root mean square reprojection error
  double max_px = 0.0;
  std::vector<Eigen::Vector2d> corners;
};

// Iterative PnP with the camera's distortion; Error when PnP fails.
BoardPose estimate_board_pose(const std::vector<Eigen::Vector2d>& corners, const BoardSpec& board,
                              const PinholeCamera& camera);

// Reprojection errors (px) of the board corners seen through cam_from_board.
std::vector<double> reprojection_errors(const std::vector<Eigen::Vector2d>& corners, const BoardSpec& board,
                                        const PinholeCamera& camera, const Pose& cam_from_board);

// The root mean square of reprojection errors (px); 0 for none.
double rms(const std::vector<double>& errors);

}  // namespace orslam::calib
