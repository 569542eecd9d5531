// Epipolar cue gamma of the LC-CRF (Du et al.): a feature that moves independently of the
// camera leaves the epipolar line of its reference position.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/calib3d.hpp>

#include "core/error.h"
#include "dynamic/dynamic_labelling.h"

namespace orslam::dynamic {
namespace {

constexpr int kRefitRounds = 3;

Eigen::Matrix3d to_eigen(const cv::Mat& f_cv) {
  Eigen::Matrix3d f;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) f(r, c) = f_cv.at<double>(r, c);
  }
  return f;
}

// (d(x_cur, F x_ref) + d(x_ref, F^T x_cur)) / 2 per pair.
std::vector<double> symmetric_distances(const Eigen::Matrix3d& f, std::span<const Eigen::Vector2d> reference,
                                        std::span<const Eigen::Vector2d> current) {
  std::vector<double> distances(reference.size());
  for (std::size_t i = 0; i < reference.size(); ++i) {
    const Eigen::Vector3d x_ref = reference[i].homogeneous();
    const Eigen::Vector3d x_cur = current[i].homogeneous();
    const Eigen::Vector3d line_cur = f * x_ref;              // epipolar line in the current image
    const Eigen::Vector3d line_ref = f.transpose() * x_cur;  // and in the reference image
    const double residual = std::abs(x_cur.dot(line_cur));   // = |x_ref . line_ref|
    const double norm_cur = line_cur.head<2>().norm(), norm_ref = line_ref.head<2>().norm();
    // On the epipole there is no line, and no direction to move off it.
    distances[i] = norm_cur > 0.0 && norm_ref > 0.0 ? 0.5 * (residual / norm_cur + residual / norm_ref) : 0.0;
  }
  return distances;
}

}  // namespace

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
  // x_cur^T F x_ref = 0 (points1 = reference, points2 = current). RANSAC is OpenCV's USAC with
  // MAGSAC++ scoring: the classic FM_RANSAC ran all its iterations on every frame of real Kinect
  // data, where a 1 px threshold keeps half to two thirds of the 90-180 pairs (TUM fr3 teddy:
  // 3.7 ms a frame, a third of tracking; MAGSAC++ 0.60 ms). After the refits below its F also
  // leaves fewer static pairs off their lines: on 300 synthetic views of 90 pairs, 0.8 px noise
  // and 30% moving, 11.2% of the static ones beyond 2 px against 18.6%, the moving ones as many
  // (84%; test KinectLikeNoiseKeepsFewStaticPairsOffTheirLines).
  const int method = options.method == EpipolarOptions::Method::ransac ? cv::USAC_MAGSAC : cv::FM_LMEDS;
  try {
    std::vector<std::uint8_t> inlier;
    const cv::Mat robust = cv::findFundamentalMat(ref, cur, method, options.ransac_threshold_px, options.confidence,
                                                  options.max_iterations, inlier);
    if (robust.rows != 3 || robust.cols != 3) return {};
    std::vector<double> distances = symmetric_distances(to_eigen(robust), reference, current);
    // The robust estimate comes from a minimal sample and may leave out inliers of the true F
    // (off a dominant plane, say). Refit on all inliers (normalized 8-point) until the inlier set
    // settles, which brings the static points' distances down to their pixel noise.
    const double threshold = options.method == EpipolarOptions::Method::ransac ? options.ransac_threshold_px : 1.0;
    std::vector<cv::Point2f> ref_in, cur_in;
    for (int round = 0; round < kRefitRounds; ++round) {
      ref_in.clear();
      cur_in.clear();
      for (std::size_t i = 0; i < n; ++i) {
        if (distances[i] < threshold) {
          ref_in.push_back(ref[i]);
          cur_in.push_back(cur[i]);
        }
      }
      if (ref_in.size() < 8) break;
      const cv::Mat refit = cv::findFundamentalMat(ref_in, cur_in, cv::FM_8POINT);
      if (refit.rows != 3 || refit.cols != 3) break;
      std::vector<double> refined = symmetric_distances(to_eigen(refit), reference, current);
      const auto count_in = [&](const std::vector<double>& d) {
        return std::count_if(d.begin(), d.end(), [&](double x) { return x < threshold; });
      };
      const bool settled = count_in(refined) <= static_cast<long>(ref_in.size());
      distances = std::move(refined);
      if (settled) break;
    }
    return distances;
  } catch (const cv::Exception&) {
    return {};  // degenerate configuration: no F, no cue
  }
}

}  // namespace orslam::dynamic
