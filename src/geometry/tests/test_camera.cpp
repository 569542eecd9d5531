#include <gtest/gtest.h>

#include "core/error.h"
#include "geometry/camera.h"

namespace orslam {
namespace {

PinholeCamera kinect_like(std::vector<double> distortion) {
  PinholeCamera cam;
  cam.width = 1280;
  cam.height = 720;
  cam.fx = 605.0;
  cam.fy = 604.5;
  cam.cx = 639.2;
  cam.cy = 366.8;
  cam.distortion = std::move(distortion);
  return cam;
}

class CameraModels : public ::testing::TestWithParam<std::vector<double>> {};

TEST_P(CameraModels, ProjectBackProjectRoundTrip) {
  const PinholeCamera cam = kinect_like(GetParam());
  for (double x = -1.0; x <= 1.0; x += 0.25) {
    for (double y = -0.5; y <= 0.5; y += 0.25) {
      const Eigen::Vector3d p(x, y, 1.7);
      const Eigen::Vector2d pixel = cam.project(p);
      EXPECT_LT((cam.back_project(pixel, p.z()) - p).norm(), 1e-9) << pixel.transpose();
      EXPECT_LT((cam.undistort_pixel(pixel) - cam.project_ideal(p)).norm(), 1e-7);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Distortions, CameraModels,
                         ::testing::Values(std::vector<double>{},
                                           std::vector<double>{0.2624, -0.9531, -0.0054, 0.0026, 1.1633},
                                           // Azure Kinect rational model k1 k2 p1 p2 k3 k4 k5 k6
                                           std::vector<double>{0.52, -2.6, 0.0006, -0.0002, 1.5, 0.4, -2.4,
                                                               1.43}));

TEST(Camera, DistortionMatchesHandComputedValue) {
  PinholeCamera cam = kinect_like({0.1, 0.01, 0.001, 0.002});
  const Eigen::Vector2d xd = cam.distort(Eigen::Vector2d(0.2, 0.1));
  // r2 = 0.05, radial = 1 + 0.005 + 0.000025
  const double radial = 1.005025;
  EXPECT_NEAR(xd.x(), 0.2 * radial + 2 * 0.001 * 0.02 + 0.002 * (0.05 + 0.08), 1e-15);
  EXPECT_NEAR(xd.y(), 0.1 * radial + 0.001 * (0.05 + 0.02) + 2 * 0.002 * 0.02, 1e-15);
}

TEST(Camera, ValidateRejectsBadModels) {
  PinholeCamera cam = kinect_like({0.1, 0.2, 0.3});
  EXPECT_THROW(cam.validate(), ConfigError);
  cam.distortion.clear();
  cam.fx = 0.0;
  EXPECT_THROW(cam.validate(), ConfigError);
}

TEST(Camera, ScaledKeepsRaysThroughPixelCentres) {
  const PinholeCamera cam = kinect_like({});
  const PinholeCamera half = cam.scaled(640, 360);
  const Eigen::Vector3d p(0.3, -0.2, 2.0);
  const Eigen::Vector2d full = cam.project(p);
  const Eigen::Vector2d small = half.project(p);
  EXPECT_NEAR((full.x() + 0.5) / 2.0 - 0.5, small.x(), 1e-12);
  EXPECT_NEAR((full.y() + 0.5) / 2.0 - 0.5, small.y(), 1e-12);
}

}  // namespace
}  // namespace orslam
