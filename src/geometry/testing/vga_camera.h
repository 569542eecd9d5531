#pragma once
// For tests and benchmarks: pinhole cameras without distortion, the principal point at
// the image centre; vga_camera is the synthetic scenes' 640 x 480 one (Kinect-like
// focal length 525 px).
#include "geometry/camera.h"

namespace orslam::test {

// A width x height camera with square pixels of this focal length, the principal
// point at the image centre.
inline PinholeCamera centred_camera(int width, int height, double focal) {
  PinholeCamera camera;
  camera.width = width;
  camera.height = height;
  camera.fx = camera.fy = focal;
  camera.cx = 0.5 * (width - 1);
  camera.cy = 0.5 * (height - 1);
  return camera;
}

inline PinholeCamera vga_camera() { return centred_camera(640, 480, 525.0); }

}  // namespace orslam::test
