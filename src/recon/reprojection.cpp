#include "recon/reprojection.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "recon/depth_points.h"

namespace orslam::recon {

void ReprojectionOptions::validate() const {
  if (!(point_spacing > 0.0)) throw ConfigError(fmt::format("point_spacing = {} must be positive", point_spacing));
  if (!(min_splat_radius >= 0.0) || !(max_splat_radius >= min_splat_radius)) {
    throw ConfigError(fmt::format("splat radius range [{}, {}] is invalid", min_splat_radius, max_splat_radius));
  }
  if (!(occlusion_tolerance >= 0.0) || !(occlusion_tolerance_quadratic >= 0.0)) {
    throw ConfigError("occlusion_tolerance and occlusion_tolerance_quadratic must be non-negative");
  }
  if (hole_fill_radius < 0) throw ConfigError(fmt::format("hole_fill_radius = {} must be non-negative", hole_fill_radius));
  if (closing_radius < 0) throw ConfigError(fmt::format("closing_radius = {} must be non-negative", closing_radius));
  if (label == 0) throw ConfigError("the mask label must be non-zero");
  if (!(splat_depth_gap >= 0.0)) throw ConfigError(fmt::format("splat_depth_gap = {} must be non-negative", splat_depth_gap));
}

namespace {

// reproject, with the z-buffer only when with_depth: without, the drawing takes 40%
// less time (its writes to a 4-byte-per-pixel image miss the cache most).
Reprojection render(const Points& points_world, const PinholeCamera& camera, const Pose& cam_from_world,
                    const ReprojectionOptions& options, const cv::Mat& depth, double depth_scale, bool with_depth) {
  options.validate();
  camera.validate();
  if (!depth.empty() && (depth.cols != camera.width || depth.rows != camera.height ||
                         (depth.type() != CV_16UC1 && depth.type() != CV_32FC1))) {
    throw DegenerateInputError(fmt::format("reprojection depth {}x{} type {}: expected {}x{} CV_16UC1 or CV_32FC1",
                                           depth.cols, depth.rows, depth.type(), camera.width, camera.height));
  }
  Reprojection out;
  if (with_depth) out.depth = cv::Mat::zeros(camera.height, camera.width, CV_32FC1);
  cv::Mat confirmed = cv::Mat::zeros(camera.height, camera.width, CV_8UC1);
  cv::Mat unmeasured = cv::Mat::zeros(camera.height, camera.width, CV_8UC1);
  const DepthInMetres measured_at(depth, depth_scale);
  // The images' pixels through raw pointers (continuous, made here): through cv::Mat's
  // members every write reloaded them.
  float* const zbuffer = with_depth ? out.depth.ptr<float>() : nullptr;
  const auto width = static_cast<std::size_t>(camera.width);
  const Eigen::Matrix3d rotation = cam_from_world.rotation();
  const Eigen::Vector3d translation = cam_from_world.translation();
  const double half_patch = 0.5 * options.point_spacing * std::max(camera.fx, camera.fy);
  const bool gap_test = !depth.empty() && options.splat_depth_gap > 0.0;
  const auto gap = static_cast<float>(options.splat_depth_gap);
  for (const Eigen::Vector3f& pw : points_world) {
    const Eigen::Vector3d p = rotation * pw.cast<double>() + translation;
    if (p.z() < options.min_depth) continue;
    const Eigen::Vector2d pixel = camera.project(p);
    const double radius = std::clamp(half_patch / p.z(), options.min_splat_radius, options.max_splat_radius);
    if (pixel.x() < -radius || pixel.y() < -radius || pixel.x() > camera.width - 1 + radius ||
        pixel.y() > camera.height - 1 + radius) {
      continue;
    }
    const auto z = static_cast<float>(p.z());
    const int u_near = static_cast<int>(std::lround(pixel.x())), v_near = static_cast<int>(std::lround(pixel.y()));
    const bool inside = u_near >= 0 && v_near >= 0 && u_near < camera.width && v_near < camera.height;
    std::uint8_t* target = confirmed.ptr<std::uint8_t>();
    if (!depth.empty()) {
      const float measured = inside ? measured_at(u_near, v_near) : 0.0f;
      const double allowed = options.occlusion_tolerance + options.occlusion_tolerance_quadratic * p.z() * p.z();
      if (!(measured > 0.0f)) {
        target = unmeasured.ptr<std::uint8_t>();
      } else if (measured < p.z() - allowed) {
        continue;  // something in front of the cloud
      } else if (options.reject_seen_through && measured > p.z() + allowed) {
        continue;  // the cloud is not there
      }
    }
    const int u0 = std::max(0, static_cast<int>(std::ceil(pixel.x() - radius)));
    const int u1 = std::min(camera.width - 1, static_cast<int>(std::floor(pixel.x() + radius)));
    const int v0 = std::max(0, static_cast<int>(std::ceil(pixel.y() - radius)));
    const int v1 = std::min(camera.height - 1, static_cast<int>(std::floor(pixel.y() + radius)));
    const auto draw = [&](int u, int v) {
      if (gap_test) {
        const float reading = measured_at(u, v);
        if (reading > 0.0f && (reading < z - gap || (options.reject_seen_through && reading > z + gap))) return;
      }
      const std::size_t at = static_cast<std::size_t>(v) * width + static_cast<std::size_t>(u);
      if (zbuffer && (zbuffer[at] == 0.0f || z < zbuffer[at])) zbuffer[at] = z;
      target[at] = 255;
    };
    if (inside) draw(u_near, v_near);
    const double r2 = radius * radius;
    for (int v = v0; v <= v1; ++v) {
      const double dv = v - pixel.y();
      for (int u = u0; u <= u1; ++u) {
        const double du = u - pixel.x();
        if (du * du + dv * dv <= r2) draw(u, v);
      }
    }
  }
  if (options.hole_fill_radius > 0 && cv::countNonZero(unmeasured) > 0) {
    const int size = 2 * options.hole_fill_radius + 1;
    cv::Mat near_confirmed;
    cv::dilate(confirmed, near_confirmed, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(size, size)));
    cv::bitwise_and(unmeasured, near_confirmed, unmeasured);
  }
  cv::bitwise_or(confirmed, unmeasured, confirmed);
  out.mask = cv::Mat::zeros(camera.height, camera.width, CV_8UC1);
  out.mask.setTo(options.label, confirmed);
  if (options.closing_radius > 0) {
    const int size = 2 * options.closing_radius + 1;
    const cv::Mat disc = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(size, size));
    cv::morphologyEx(out.mask, out.mask, cv::MORPH_CLOSE, disc);
  }
  return out;
}

}  // namespace

Reprojection reproject(const Points& points_world, const PinholeCamera& camera, const Pose& cam_from_world,
                       const ReprojectionOptions& options, const cv::Mat& depth, double depth_scale) {
  return render(points_world, camera, cam_from_world, options, depth, depth_scale, true);
}

cv::Mat reproject_mask(const Points& points_world, const PinholeCamera& camera, const Pose& cam_from_world,
                       const ReprojectionOptions& options, const cv::Mat& depth, double depth_scale) {
  return render(points_world, camera, cam_from_world, options, depth, depth_scale, false).mask;
}

}  // namespace orslam::recon
