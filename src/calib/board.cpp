#include "calib/board.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"

namespace orslam::calib {
namespace {

cv::Mat camera_matrix(const PinholeCamera& camera) {
  return (cv::Mat_<double>(3, 3) << camera.fx, 0.0, camera.cx, 0.0, camera.fy, camera.cy, 0.0, 0.0, 1.0);
}

cv::Mat distortion_coefficients(const PinholeCamera& camera) {
  cv::Mat d(static_cast<int>(camera.distortion.size()), 1, CV_64F);
  for (std::size_t i = 0; i < camera.distortion.size(); ++i) d.at<double>(static_cast<int>(i)) = camera.distortion[i];
  return d;
}

// Mean grey level in a small window around p (bilinear enough for a square's centre).
double mean_intensity(const cv::Mat& gray, const Eigen::Vector2d& p, int half) {
  const int x = static_cast<int>(std::lround(p.x()));
  const int y = static_cast<int>(std::lround(p.y()));
  const cv::Rect window = cv::Rect(x - half, y - half, 2 * half + 1, 2 * half + 1) & cv::Rect(0, 0, gray.cols, gray.rows);
  if (window.area() == 0) return -1.0;
  return cv::mean(gray(window))[0];
}

}  // namespace

void BoardSpec::validate() const {
  if (cols < 2 || rows < 2) throw ConfigError(fmt::format("board must have at least 2x2 inner corners, got {}x{}", cols, rows));
  if (!(square > 0.0)) throw ConfigError(fmt::format("board square size must be positive, got {}", square));
}

std::vector<Eigen::Vector3d> BoardSpec::object_points() const {
  std::vector<Eigen::Vector3d> points;
  points.reserve(static_cast<std::size_t>(corner_count()));
  for (int k = 0; k < corner_count(); ++k) points.emplace_back((k % cols) * square, (k / cols) * square, 0.0);
  return points;
}

BoardSpec parse_board_size(const std::string& text, double square) {
  const auto x = text.find_first_of("xX");
  BoardSpec board;
  board.square = square;
  const auto parse = [&](std::string_view s, int& value) {
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
    return ec == std::errc() && end == s.data() + s.size();
  };
  if (x == std::string::npos || !parse(std::string_view(text).substr(0, x), board.cols) ||
      !parse(std::string_view(text).substr(x + 1), board.rows)) {
    throw ConfigError(fmt::format("board size must read COLSxROWS of inner corners (e.g. 9x6), got '{}'", text));
  }
  board.validate();
  return board;
}

std::optional<std::vector<Eigen::Vector2d>> detect_board(const cv::Mat& gray, const BoardSpec& board) {
  board.validate();
  cv::Mat image = gray;
  if (gray.channels() == 3) cv::cvtColor(gray, image, cv::COLOR_BGR2GRAY);
  if (image.depth() != CV_8U) image.convertTo(image, CV_8U);
  std::vector<cv::Point2f> found;
  const cv::Size pattern(board.cols, board.rows);
  if (!cv::findChessboardCorners(image, pattern, found,
                                 cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE)) {
    return std::nullopt;
  }
  // Search window about a quarter of a square, so that it never reaches the next corner.
  const double square_px = cv::norm(found[1] - found[0]);
  const int window = std::clamp(static_cast<int>(square_px * 0.25), 2, 11);
  cv::cornerSubPix(image, found, cv::Size(window, window), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS | cv::TermCriteria::COUNT, 100, 1e-4));
  std::vector<Eigen::Vector2d> corners;
  corners.reserve(found.size());
  for (const cv::Point2f& p : found) corners.emplace_back(p.x, p.y);
  if ((board.cols + board.rows) % 2 == 1) {
    // Centre of the square outside corner 0, diagonal to it, against the one outside the last corner.
    const auto outside = [&](std::size_t corner, std::size_t along_row, std::size_t along_col) {
      return corners[corner] - 0.5 * (corners[along_row] - corners[corner]) - 0.5 * (corners[along_col] - corners[corner]);
    };
    const std::size_t n = corners.size();
    const std::size_t c = static_cast<std::size_t>(board.cols);
    const double step = (corners[1] - corners[0]).norm();
    const int half = std::max(1, static_cast<int>(step * 0.15));
    const double first = mean_intensity(image, outside(0, 1, c), half);
    const double last = mean_intensity(image, outside(n - 1, n - 2, n - 1 - c), half);
    if (first >= 0.0 && last >= 0.0 && first > last) std::reverse(corners.begin(), corners.end());
  }
  return corners;
}

std::vector<double> reprojection_errors(const std::vector<Eigen::Vector2d>& corners, const BoardSpec& board,
                                        const PinholeCamera& camera, const Pose& cam_from_board) {
  const std::vector<Eigen::Vector3d> object = board.object_points();
  std::vector<double> errors;
  errors.reserve(corners.size());
  for (std::size_t k = 0; k < corners.size(); ++k) {
    const Eigen::Vector3d p = cam_from_board * object[k];
    errors.push_back(p.z() > 0.0 ? (camera.project(p) - corners[k]).norm() : std::numeric_limits<double>::infinity());
  }
  return errors;
}

BoardPose estimate_board_pose(const std::vector<Eigen::Vector2d>& corners, const BoardSpec& board,
                              const PinholeCamera& camera) {
  if (corners.size() != static_cast<std::size_t>(board.corner_count())) {
    throw Error(fmt::format("PnP needs {} corners, got {}", board.corner_count(), corners.size()));
  }
  std::vector<cv::Point3d> object;
  for (const Eigen::Vector3d& p : board.object_points()) object.emplace_back(p.x(), p.y(), p.z());
  std::vector<cv::Point2d> image;
  for (const Eigen::Vector2d& p : corners) image.emplace_back(p.x(), p.y());
  cv::Mat rvec, tvec;
  if (!cv::solvePnP(object, image, camera_matrix(camera), distortion_coefficients(camera), rvec, tvec, false,
                    cv::SOLVEPNP_ITERATIVE)) {
    throw Error("PnP failed on the board corners");
  }
  BoardPose result;
  result.cam_from_board = make_pose(so3_exp(Eigen::Vector3d(rvec.at<double>(0), rvec.at<double>(1), rvec.at<double>(2))),
                                    Eigen::Vector3d(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2)));
  result.corners = corners;
  const std::vector<double> errors = reprojection_errors(corners, board, camera, result.cam_from_board);
  double sum = 0.0;
  for (double e : errors) {
    sum += e * e;
    result.max_px = std::max(result.max_px, e);
  }
  result.rms_px = std::sqrt(sum / static_cast<double>(errors.size()));
  return result;
}

double rms(const std::vector<double>& errors) {
  double sum = 0.0;
  for (double e : errors) sum += e * e;
  return errors.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(errors.size()));
}

}  // namespace orslam::calib
