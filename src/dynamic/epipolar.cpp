// Epipolar cue gamma of the LC-CRF (Du et al.): a feature that moves independently of the
// camera leaves the epipolar line of its reference position.
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/calib3d.hpp>

#include "core/error.h"
#include "dynamic/dynamic_labelling.h"

namespace orslam::dynamic {

void EpipolarOptions::validate() const {
  if (method != Method::ransac && method != Method::lmeds) throw ConfigError("EpipolarOptions: unknown method");
  if (!(ransac_threshold_px > 0.0)) throw ConfigError("EpipolarOptions: ransac_threshold_px must be > 0");
  if (!(confidence > 0.0 && confidence < 1.0)) throw ConfigError("EpipolarOptions: confidence must be in (0, 1)");
  if (max_iterations < 1) throw ConfigError("EpipolarOptions: max_iterations must be >= 1");
}

std::vector<double> epipolar_distances(std::span<const Eigen::Vector2d> reference,
                                       std::span<const Eigen::Vector2d> current, const EpipolarOptions& options) {
  options.validate();
  if (reference.size() != current.size()) {
    throw DegenerateInputError("epipolar_distances: " + std::to_string(reference.size()) + " reference but " +
                               std::to_string(current.size()) + " current pixels");
  }
  const std::size_t n = reference.size();
  if (n < 8) return {};
  std::vector<cv::Point2f> ref(n), cur(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!reference[i].allFinite() || !current[i].allFinite()) {
      throw DegenerateInputError("epipolar_distances: pixel pair " + std::to_string(i) + " is not finite");
    }
    ref[i] = cv::Point2f(static_cast<float>(reference[i].x()), static_cast<float>(reference[i].y()));
    cur[i] = cv::Point2f(static_cast<float>(current[i].x()), static_cast<float>(current[i].y()));
  }
  // x_cur^T F x_ref = 0 (points1 = reference, points2 = current).
  const int method = options.method == EpipolarOptions::Method::ransac ? cv::FM_RANSAC : cv::FM_LMEDS;
  cv::Mat f_cv;
  try {
    std::vector<std::uint8_t> inlier;
    f_cv = cv::findFundamentalMat(ref, cur, method, options.ransac_threshold_px, options.confidence,
                                  options.max_iterations, inlier);
    if (f_cv.rows != 3 || f_cv.cols != 3) return {};
    // The robust estimate comes from a minimal sample; refit on all its inliers (normalized
    // 8-point), which brings the static points' distances down to their pixel noise.
    std::vector<cv::Point2f> ref_in, cur_in;
    for (std::size_t i = 0; i < n; ++i) {
      if (inlier[i]) {
        ref_in.push_back(ref[i]);
        cur_in.push_back(cur[i]);
      }
    }
    if (ref_in.size() >= 8) {
      const cv::Mat refit = cv::findFundamentalMat(ref_in, cur_in, cv::FM_8POINT);
      if (refit.rows == 3 && refit.cols == 3) f_cv = refit;
    }
  } catch (const cv::Exception&) {
    return {};  // degenerate configuration: no F, no cue
  }
  Eigen::Matrix3d f;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) f(r, c) = f_cv.at<double>(r, c);
  }
  std::vector<double> distances(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d x_ref = reference[i].homogeneous();
    const Eigen::Vector3d x_cur = current[i].homogeneous();
    const Eigen::Vector3d line_cur = f * x_ref;               // epipolar line in the current image
    const Eigen::Vector3d line_ref = f.transpose() * x_cur;   // and in the reference image
    const double residual = std::abs(x_cur.dot(line_cur));    // = |x_ref . line_ref|
    const double norm_cur = line_cur.head<2>().norm(), norm_ref = line_ref.head<2>().norm();
    if (norm_cur <= 0.0 || norm_ref <= 0.0) {
      distances[i] = 0.0;  // the point sits on the epipole: no direction to move off its line
      continue;
    }
    distances[i] = 0.5 * (residual / norm_cur + residual / norm_ref);
  }
  return distances;
}

}  // namespace orslam::dynamic
