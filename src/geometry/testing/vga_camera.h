#pragma once
// For tests and benchmarks: the 640 x 480 pinhole camera of the synthetic scenes
// (Kinect-like focal length 525 px, principal point at the image centre, no distortion).
#include "geometry/camera.h"

namespace orslam::test {

inline PinholeCamera vga_camera() {
  PinholeCamera camera;
  camera.width = 640;
  camera.height = 480;
  camera.fx = camera.fy = 525.0;
  camera.cx = 319.5;
  camera.cy = 239.5;
  return camera;
}

}  // namespace orslam::test
