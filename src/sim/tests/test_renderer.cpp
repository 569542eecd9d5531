#include <gtest/gtest.h>

#include "io/rig.h"
#include "sim/renderer.h"
#include "sim/sensor.h"

namespace orslam::sim {
namespace {

PinholeCamera test_camera() {
  PinholeCamera c;
  c.width = 160;
  c.height = 120;
  c.fx = c.fy = 100;
  c.cx = 79.5;
  c.cy = 59.5;
  return c;
}

MaterialLibrary plain_materials() {
  MaterialLibrary lib;
  Material m;
  m.tint = Eigen::Vector3f(0.5f, 0.5f, 0.5f);
  lib.add(m);
  return lib;
}

TEST(Renderer, FrontoParallelQuadHasExactDepthLabelsAndEdges) {
  // A 1 x 1 m quad at z = 2 m facing the camera covers |x|, |y| <= 0.5 m -> 25 px around the centre.
  Mesh mesh;
  add_quad(mesh, {-0.5, 0.5, 2}, {0.5, 0.5, 2}, {0.5, -0.5, 2}, {-0.5, -0.5, 2}, {0, 0}, {1, 1}, 0, kOrTable);
  Renderer renderer(test_camera());
  RenderBuffers out;
  renderer.render({{&mesh, Pose::Identity()}}, plain_materials(), Lighting{}, Pose::Identity(), out);
  EXPECT_FLOAT_EQ(out.depth.at<float>(60, 80), 2.0f);
  EXPECT_EQ(out.labels.at<std::uint8_t>(60, 80), kOrTable);
  EXPECT_NEAR(out.cos_incidence.at<float>(59, 79), 1.0f, 1e-4);
  // Pixel centres inside x in [79.5 - 25, 79.5 + 25] are covered, the next ones are not.
  EXPECT_EQ(out.labels.at<std::uint8_t>(60, 55), kOrTable);
  EXPECT_EQ(out.labels.at<std::uint8_t>(60, 54), 0);
  EXPECT_EQ(out.labels.at<std::uint8_t>(60, 104), kOrTable);
  EXPECT_EQ(out.labels.at<std::uint8_t>(60, 105), 0);
  EXPECT_EQ(out.depth.at<float>(60, 105), 0.0f);
  // Active IR falls with the square of the distance.
  EXPECT_NEAR(out.ir.at<float>(59, 79) * 4.0f, 0.5f * (0.55f + 0.45f), 1e-3);
}

TEST(Renderer, ClipsAtTheNearPlaneAndKeepsTheNearestSurface) {
  // A floor 1 m below the camera (y down) extends behind the camera: it must fill
  // exactly the rows below the horizon with depth z = 1 / ((v - cy) / fy).
  Mesh floor;
  add_quad(floor, {-50, 1, -50}, {50, 1, -50}, {50, 1, 50}, {-50, 1, 50}, {0, 0}, {1, 1}, 0, 0, 4, 4);
  Mesh wall;  // a small nearer quad occluding part of the floor
  add_quad(wall, {-0.2, 0.9, 1.5}, {0.2, 0.9, 1.5}, {0.2, 0.5, 1.5}, {-0.2, 0.5, 1.5}, {0, 0}, {1, 1}, 0, kHuman);
  MaterialLibrary lib = plain_materials();
  lib.materials[0].two_sided = true;
  Renderer renderer(test_camera());
  RenderBuffers out;
  renderer.render({{&floor, Pose::Identity()}, {&wall, Pose::Identity()}}, lib, Lighting{}, Pose::Identity(), out);
  for (int v = 64; v < 120; v += 7) {
    const double expected = 1.0 / ((v - 59.5) / 100.0);
    EXPECT_NEAR(out.depth.at<float>(v, 10), expected, 1e-4 * expected) << v;
  }
  EXPECT_EQ(out.depth.at<float>(50, 10), 0.0f);
  EXPECT_EQ(out.labels.at<std::uint8_t>(100, 80), kHuman);  // wall covers v in [93, 119] at z = 1.5
  EXPECT_NEAR(out.depth.at<float>(100, 80), 1.5f, 1e-5);
}

TEST(Sensor, DepthNoiseGrowsWithRangeAndHolesAppearOutOfRange) {
  SensorModel model;
  cv::Mat depth(100, 100, CV_32F, cv::Scalar(1.0f));
  depth.colRange(50, 100).setTo(4.0f);
  depth.rowRange(0, 10).setTo(7.0f);  // beyond range
  const cv::Mat cosine(100, 100, CV_32F, cv::Scalar(1.0f));
  const cv::Mat mm = make_depth_image(depth, cosine, model, 42);
  auto spread = [&](int c0, int c1) {
    cv::Mat roi;
    mm(cv::Range(20, 100), cv::Range(c0, c1)).convertTo(roi, CV_64F);
    cv::Mat mask = roi > 0;
    cv::Scalar mean, sd;
    cv::meanStdDev(roi, mean, sd, mask);
    return sd[0];
  };
  const double near_sd = spread(0, 45), far_sd = spread(55, 100);
  EXPECT_NEAR(near_sd, 1000 * (model.depth_sigma0 + model.depth_sigma_k), 1.0);
  EXPECT_NEAR(far_sd, 1000 * (model.depth_sigma0 + model.depth_sigma_k * 16), 3.0);
  EXPECT_EQ(cv::countNonZero(mm.rowRange(0, 10)), 0);
  EXPECT_EQ(make_depth_image(depth, cosine, model, 42).at<std::uint16_t>(50, 20), mm.at<std::uint16_t>(50, 20));
}

}  // namespace
}  // namespace orslam::sim

namespace orslam::sim {
namespace {

TEST(Renderer, DistortedCameraSeesThePlaneEverywhereAtItsDepth) {
  PinholeCamera cam = test_camera();
  cam.distortion = {-0.2, 0.05, 0.001, -0.001, 0.0};  // barrel: the image sees more than the ideal pinhole
  Mesh wall;
  add_quad(wall, {-5, 5, 2}, {5, 5, 2}, {5, -5, 2}, {-5, -5, 2}, {0, 0}, {1, 1}, 0, kOrTable, 4, 4);
  Renderer renderer(cam);
  RenderBuffers out;
  renderer.render({{&wall, Pose::Identity()}}, plain_materials(), Lighting{}, Pose::Identity(), out);
  EXPECT_EQ(cv::countNonZero(out.labels == kOrTable), cam.width * cam.height);
  double lo, hi;
  cv::minMaxLoc(out.depth, &lo, &hi);
  EXPECT_NEAR(lo, 2.0, 1e-5);
  EXPECT_NEAR(hi, 2.0, 1e-5);
}

}  // namespace
}  // namespace orslam::sim
