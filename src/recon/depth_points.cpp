#include "recon/depth_points.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/error.h"

namespace orslam::recon {

void BackProjectionOptions::validate() const {
  if (pixel_stride < 1) throw ConfigError(fmt::format("pixel_stride = {} must be at least 1", pixel_stride));
  if (!(min_depth >= 0.0) || !(max_depth > min_depth)) {
    throw ConfigError(fmt::format("depth range [{}, {}] is empty", min_depth, max_depth));
  }
}

DepthBackProjector::DepthBackProjector(const PinholeCamera& camera, double depth_scale)
    : camera_(camera), depth_scale_(depth_scale) {
  camera_.validate();
  if (!(depth_scale > 0.0)) throw ConfigError(fmt::format("depth_scale = {} must be positive", depth_scale));
  rays_.resize(static_cast<std::size_t>(camera_.width) * static_cast<std::size_t>(camera_.height));
  for (int v = 0; v < camera_.height; ++v) {
    for (int u = 0; u < camera_.width; ++u) {
      const Eigen::Vector3d ray = camera_.back_project(Eigen::Vector2d(u, v), 1.0);
      rays_[static_cast<std::size_t>(v) * static_cast<std::size_t>(camera_.width) + static_cast<std::size_t>(u)] =
          ray.head<2>().cast<float>();
    }
  }
}

Points DepthBackProjector::back_project(const cv::Mat& depth, const cv::Mat& mask,
                                        const BackProjectionOptions& options) const {
  Points points;
  points.reserve(static_cast<std::size_t>(depth.total()) / static_cast<std::size_t>(std::max(1, options.pixel_stride * options.pixel_stride)) / 4);
  back_project(depth, mask, options, points);
  return points;
}

void DepthBackProjector::check_images(const cv::Mat& depth, const cv::Mat& mask) const {
  if (depth.cols != camera_.width || depth.rows != camera_.height || (depth.type() != CV_16UC1 && depth.type() != CV_32FC1)) {
    throw DegenerateInputError(fmt::format("depth image {}x{} type {}: expected {}x{} CV_16UC1 or CV_32FC1", depth.cols,
                                           depth.rows, depth.type(), camera_.width, camera_.height));
  }
  if (!mask.empty() && (mask.size() != depth.size() || mask.type() != CV_8UC1)) {
    throw DegenerateInputError(fmt::format("mask {}x{} type {}: expected {}x{} CV_8UC1", mask.cols, mask.rows,
                                           mask.type(), depth.cols, depth.rows));
  }
}

void DepthBackProjector::back_project(const cv::Mat& depth, const cv::Mat& mask, const BackProjectionOptions& options,
                                      Points& points) const {
  options.validate();
  check_images(depth, mask);
  const DepthInMetres metres_at(depth, depth_scale_);
  const auto min_depth = static_cast<float>(options.min_depth), max_depth = static_cast<float>(options.max_depth);
  points.clear();
  for (int v = 0; v < depth.rows; v += options.pixel_stride) {
    const std::uint8_t* mask_row = mask.empty() ? nullptr : mask.ptr<std::uint8_t>(v);
    const Eigen::Vector2f* ray_row = rays_.data() + static_cast<std::size_t>(v) * static_cast<std::size_t>(depth.cols);
    for (int u = 0; u < depth.cols; u += options.pixel_stride) {
      if (mask_row != nullptr && mask_row[u] == 0) continue;
      const float z = metres_at(u, v);
      if (!(z >= min_depth && z <= max_depth)) continue;
      points.emplace_back(ray_row[u].x() * z, ray_row[u].y() * z, z);
    }
  }
}

Normals DepthBackProjector::image_normals(const cv::Mat& depth, const cv::Mat& mask, const Points& points_cam, int step,
                                          float max_jump) const {
  check_images(depth, mask);
  Normals normals(points_cam.size(), Eigen::Vector3f::Zero());
  const auto outside = [&](int u, int v) { return !mask.empty() && mask.ptr<std::uint8_t>(v)[u] == 0; };
  const DepthInMetres metres_at(depth, depth_scale_);
  const auto point_at = [&](int u, int v, float& z) {
    z = metres_at(u, v);
    const Eigen::Vector2f& ray = rays_[static_cast<std::size_t>(v) * static_cast<std::size_t>(camera_.width) + static_cast<std::size_t>(u)];
    return Eigen::Vector3f(ray.x() * z, ray.y() * z, z);
  };
  for (std::size_t i = 0; i < points_cam.size(); ++i) {
    if (!(points_cam[i].z() > 0.0f)) continue;
    const Eigen::Vector2d pixel = camera_.project(points_cam[i].cast<double>());
    const int u = static_cast<int>(std::lround(pixel.x())), v = static_cast<int>(std::lround(pixel.y()));
    if (u - step < 0 || v - step < 0 || u + step >= camera_.width || v + step >= camera_.height) continue;
    if (outside(u - step, v) || outside(u + step, v) || outside(u, v - step) || outside(u, v + step)) continue;
    float zl = 0, zr = 0, zu = 0, zd = 0, zc = metres_at(u, v);
    const Eigen::Vector3f left = point_at(u - step, v, zl), right = point_at(u + step, v, zr);
    const Eigen::Vector3f up = point_at(u, v - step, zu), down = point_at(u, v + step, zd);
    if (!(std::min({zl, zr, zu, zd, zc}) > 0.0f)) continue;
    // A smooth surface, however steep, keeps the centre between its neighbours; an edge
    // or a silhouette does not.
    if (std::abs(zl + zr - 2.0f * zc) > max_jump || std::abs(zu + zd - 2.0f * zc) > max_jump) continue;
    const Eigen::Vector3f n = (right - left).cross(down - up);
    const float length = n.norm();
    if (length > 0.0f) normals[i] = n / length;
  }
  return normals;
}

}  // namespace orslam::recon
