#include "slam/frame.h"

#include <algorithm>
#include <cmath>

namespace orslam::slam {

FrameGeometry FrameGeometry::make(const PinholeCamera& camera, double depth_scale, double bf, double close_depth,
                                  const features::OrbExtractor& extractor) {
  FrameGeometry g;
  g.camera = camera;
  g.depth_scale = depth_scale;
  g.bf = bf;
  g.close_depth = close_depth;
  g.scales = extractor.scales();
  g.sigma2 = extractor.level_sigma2();
  g.inv_sigma2 = extractor.inv_level_sigma2();
  g.levels = static_cast<int>(g.scales.size());
  g.log_scale_factor = std::log(extractor.options().scale_factor);
  if (camera.has_distortion()) {
    const double w = camera.width, h = camera.height;
    const Eigen::Vector2d corners[4] = {camera.undistort_pixel({0, 0}), camera.undistort_pixel({w, 0}),
                                        camera.undistort_pixel({0, h}), camera.undistort_pixel({w, h})};
    g.min_x = std::min(corners[0].x(), corners[2].x());
    g.max_x = std::max(corners[1].x(), corners[3].x());
    g.min_y = std::min(corners[0].y(), corners[1].y());
    g.max_y = std::max(corners[2].y(), corners[3].y());
  } else {
    g.max_x = camera.width;
    g.max_y = camera.height;
  }
  g.grid_inv_w = kGridCols / (g.max_x - g.min_x);
  g.grid_inv_h = kGridRows / (g.max_y - g.min_y);
  return g;
}

int FrameGeometry::predict_level(double distance, double max_distance) const {
  const double ratio = max_distance / distance;
  const int level = static_cast<int>(std::ceil(std::log(ratio) / log_scale_factor));
  return std::clamp(level, 0, levels - 1);
}

std::vector<int> FrameFeatures::in_area(const FrameGeometry& g, double x, double y, double r, int min_level,
                                        int max_level) const {
  std::vector<int> out;
  const int c0 = std::max(0, static_cast<int>(std::floor((x - g.min_x - r) * g.grid_inv_w)));
  const int c1 = std::min(FrameGeometry::kGridCols - 1, static_cast<int>(std::ceil((x - g.min_x + r) * g.grid_inv_w)));
  const int r0 = std::max(0, static_cast<int>(std::floor((y - g.min_y - r) * g.grid_inv_h)));
  const int r1 = std::min(FrameGeometry::kGridRows - 1, static_cast<int>(std::ceil((y - g.min_y + r) * g.grid_inv_h)));
  if (c0 > c1 || r0 > r1) return out;
  const double r2 = r * r;
  for (int cy = r0; cy <= r1; ++cy) {
    for (int cx = c0; cx <= c1; ++cx) {
      for (int i : grid[static_cast<std::size_t>(cy * FrameGeometry::kGridCols + cx)]) {
        const auto ui = static_cast<std::size_t>(i);
        const int level = keypoints[ui].octave;
        if (min_level >= 0 && level < min_level) continue;
        if (max_level >= 0 && level > max_level) continue;
        if ((points[ui] - Eigen::Vector2d(x, y)).squaredNorm() < r2) out.push_back(i);
      }
    }
  }
  return out;
}

Eigen::Vector3d FrameFeatures::back_project(const FrameGeometry& g, std::size_t i) const {
  const double z = depth[i];
  return {(points[i].x() - g.camera.cx) * z / g.camera.fx, (points[i].y() - g.camera.cy) * z / g.camera.fy, z};
}

FrameFeatures make_frame_features(const cv::Mat& gray, const cv::Mat& depth, const FrameGeometry& g,
                                  const features::OrbExtractor& extractor) {
  features::OrbFeatures orb = extractor.extract(gray);
  FrameFeatures f;
  f.keypoints = std::move(orb.keypoints);
  f.descriptors = orb.descriptors;
  const std::size_t n = f.keypoints.size();
  f.points.resize(n);
  f.depth.assign(n, -1.0f);
  f.u_right.assign(n, -1.0f);
  const bool distorted = g.camera.has_distortion();
  for (std::size_t i = 0; i < n; ++i) {
    const cv::Point2f& pt = f.keypoints[i].pt;
    f.points[i] = distorted ? g.camera.undistort_pixel({pt.x, pt.y}) : Eigen::Vector2d(pt.x, pt.y);
    if (!depth.empty()) {
      const int u = static_cast<int>(std::lround(pt.x)), v = static_cast<int>(std::lround(pt.y));
      if (u >= 0 && v >= 0 && u < depth.cols && v < depth.rows) {
        const std::uint16_t raw = depth.at<std::uint16_t>(v, u);
        if (raw > 0) {
          const double z = raw / g.depth_scale;
          f.depth[i] = static_cast<float>(z);
          f.u_right[i] = static_cast<float>(f.points[i].x() - g.bf / z);
        }
      }
    }
  }
  assign_to_grid(f, g);
  return f;
}

void assign_to_grid(FrameFeatures& f, const FrameGeometry& g) {
  f.grid.assign(static_cast<std::size_t>(FrameGeometry::kGridCols * FrameGeometry::kGridRows), {});
  for (std::size_t i = 0; i < f.points.size(); ++i) {
    const int cx = static_cast<int>(std::floor((f.points[i].x() - g.min_x) * g.grid_inv_w));
    const int cy = static_cast<int>(std::floor((f.points[i].y() - g.min_y) * g.grid_inv_h));
    if (cx >= 0 && cy >= 0 && cx < FrameGeometry::kGridCols && cy < FrameGeometry::kGridRows) {
      f.grid[static_cast<std::size_t>(cy * FrameGeometry::kGridCols + cx)].push_back(static_cast<int>(i));
    }
  }
}

void Frame::reset_matches() {
  landmarks.assign(features.size(), kNoId);
  outlier.assign(features.size(), 0);
  dynamic.assign(features.size(), 0);
  on_person.assign(features.size(), 0);
}

int Frame::tracked_count() const {
  int n = 0;
  for (std::size_t i = 0; i < landmarks.size(); ++i) {
    if (landmarks[i] != kNoId && !outlier[i] && !dynamic[i]) ++n;
  }
  return n;
}

}  // namespace orslam::slam
