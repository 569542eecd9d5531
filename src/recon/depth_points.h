#pragma once
// Back-projection of a depth image (under a mask) to points in the camera frame.
// The undistorted ray of every pixel is computed once per camera, so a frame costs
// one multiply per pixel even with lens distortion.
#include <cstdint>

#include <opencv2/core.hpp>

#include "geometry/camera.h"
#include "recon/point_cloud.h"

namespace orslam::recon {

// A depth image's reading at a pixel in metres, read in place: CV_16UC1 in units of
// 1/depth_scale metres, or CV_32FC1 in metres (the caller checks the type). The data
// pointer and row stride are held by value: read through the cv::Mat, every call
// reloaded them (the caller's writes to other images may alias them), a tenth of
// reprojection's drawing time. The image must outlive the reader.
class DepthInMetres {
 public:
  DepthInMetres(const cv::Mat& depth, double depth_scale)
      : data_(depth.data), step_(depth.empty() ? 0 : depth.step[0]), scaled_(depth.type() == CV_16UC1),
        scale_(static_cast<float>(1.0 / depth_scale)) {}
  float operator()(int u, int v) const {
    const std::uint8_t* row = data_ + static_cast<std::size_t>(v) * step_;
    return scaled_ ? static_cast<float>(reinterpret_cast<const std::uint16_t*>(row)[u]) * scale_
                   : reinterpret_cast<const float*>(row)[u];
  }

 private:
  const std::uint8_t* data_;
  std::size_t step_;
  bool scaled_;
  float scale_;
};

struct BackProjectionOptions {
  int pixel_stride = 1;     // use every n-th row and column
  double min_depth = 0.1;   // metres; smaller depths (0 = no reading) are invalid
  double max_depth = 8.0;   // metres
  void validate() const;
};

class DepthBackProjector {
 public:
  // depth_scale: stored value / depth_scale = metres for CV_16UC1 depth (1000 for mm).
  DepthBackProjector(const PinholeCamera& camera, double depth_scale);

  // Points (camera frame) of the pixels where mask != 0 (an empty mask selects all)
  // and the depth is valid. depth: CV_16UC1 (scaled) or CV_32FC1 (metres), camera size.
  // Throws DegenerateInputError on a size or type mismatch.
  Points back_project(const cv::Mat& depth, const cv::Mat& mask, const BackProjectionOptions& options = {}) const;
  // The same into `points` (replaced), whose memory is reused: a caller that keeps it
  // between frames touches no fresh pages (a page fault costs ~9 us on a VM).
  void back_project(const cv::Mat& depth, const cv::Mat& mask, const BackProjectionOptions& options, Points& points) const;

  // Surface normals (camera frame) at the pixels the points project to, from the depth
  // image alone: the cross product of the back-projected pixels `step` to either side,
  // across and down (organized-cloud normals). Zero where a point falls outside the
  // image, one of those pixels lies outside the mask (when given) or has no reading, or
  // the centre's depth lies more than max_jump metres off the mean of two opposite
  // neighbours' (an edge, not a steep surface). Orders of magnitude cheaper than a k-NN fit.
  // Throws DegenerateInputError on a size or type mismatch, as back_project.
  Normals image_normals(const cv::Mat& depth, const cv::Mat& mask, const Points& points_cam, int step, float max_jump) const;

  const PinholeCamera& camera() const { return camera_; }
  double depth_scale() const { return depth_scale_; }

 private:
  // DegenerateInputError unless depth is CV_16UC1 or CV_32FC1 of the camera's size and
  // mask is empty or CV_8UC1 of the same size.
  void check_images(const cv::Mat& depth, const cv::Mat& mask) const;

  PinholeCamera camera_;
  double depth_scale_;
  std::vector<Eigen::Vector2f> rays_;  // (x/z, y/z) per pixel, row-major
};

}  // namespace orslam::recon
