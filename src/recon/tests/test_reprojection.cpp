#include <algorithm>
#include <random>

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "recon/reprojection.h"
#include "synthetic.h"

namespace orslam::recon {
namespace {

// A 0.8 x 0.6 m plane at z = 2 m in front of the camera, 10 mm spacing.
Points plane_points() {
  Points points;
  for (int i = 0; i <= 80; ++i) {
    for (int j = 0; j <= 60; ++j) points.emplace_back(-0.4f + 0.01f * static_cast<float>(i), -0.3f + 0.01f * static_cast<float>(j), 2.0f);
  }
  return points;
}

TEST(Reprojection, KnownPlaneGivesItsRectangle) {
  const PinholeCamera camera = testing::vga_camera();
  const Reprojection r = reproject(plane_points(), camera, Pose::Identity());
  // Projected rectangle: u in 319.5 +- 525*0.2 (= 105), v in 239.5 +- 78.75, plus the splat rim.
  const cv::Rect box = cv::boundingRect(r.mask);
  EXPECT_NEAR(box.x, 319.5 - 105.0, 3.0);
  EXPECT_NEAR(box.x + box.width - 1, 319.5 + 105.0, 3.0);
  EXPECT_NEAR(box.y, 239.5 - 78.75, 3.0);
  EXPECT_NEAR(box.y + box.height - 1, 239.5 + 78.75, 3.0);
  const double area = cv::countNonZero(r.mask);
  EXPECT_NEAR(area, 210.0 * 157.5, 0.04 * 210.0 * 157.5);
  // No holes inside: the splats (radius f * 5 mm / z = 1.3 px) plus closing cover the 2.6 px spacing.
  EXPECT_EQ(cv::countNonZero(r.mask(cv::Rect(230, 170, 180, 140))), 180 * 140);
  EXPECT_NEAR(r.depth.at<float>(240, 320), 2.0f, 1e-4f);
}

// Without depth, hole filling or closing, the mask is the union of the splats and the
// z-buffer the nearest splat at each pixel: both against a pixel-by-pixel disc test,
// for points of every splat size, near the image's borders too.
TEST(Reprojection, SplatsAreTheDiscsOfTheirPoints) {
  const PinholeCamera camera = testing::vga_camera();
  const ReprojectionOptions options{.closing_radius = 0};
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> lateral(-1.4f, 1.4f), depth(0.25f, 4.0f);
  Points points;
  for (int i = 0; i < 400; ++i) {
    const float z = depth(rng);
    points.emplace_back(lateral(rng) * z * 0.5f, lateral(rng) * z * 0.4f, z);
  }
  const Reprojection r = reproject(points, camera, Pose::Identity(), options);
  cv::Mat mask = cv::Mat::zeros(camera.height, camera.width, CV_8UC1);
  cv::Mat nearest = cv::Mat::zeros(camera.height, camera.width, CV_32FC1);
  for (const Eigen::Vector3f& p : points) {
    const Eigen::Vector2d pixel = camera.project(p.cast<double>());
    const double radius = std::clamp(0.5 * options.point_spacing * camera.fx / p.z(), options.min_splat_radius,
                                     options.max_splat_radius);
    const auto draw = [&](int u, int v) {
      mask.at<std::uint8_t>(v, u) = options.label;
      float& z = nearest.at<float>(v, u);
      if (z == 0.0f || p.z() < z) z = p.z();
    };
    const int u_near = static_cast<int>(std::lround(pixel.x())), v_near = static_cast<int>(std::lround(pixel.y()));
    if (u_near >= 0 && v_near >= 0 && u_near < camera.width && v_near < camera.height) draw(u_near, v_near);
    for (int v = 0; v < camera.height; ++v) {
      for (int u = 0; u < camera.width; ++u) {
        if ((u - pixel.x()) * (u - pixel.x()) + (v - pixel.y()) * (v - pixel.y()) <= radius * radius) draw(u, v);
      }
    }
  }
  EXPECT_GT(cv::countNonZero(mask), 2000);
  EXPECT_EQ(cv::countNonZero(r.mask != mask), 0);
  EXPECT_EQ(cv::countNonZero(r.depth != nearest), 0);
}

// The plane's splats reach a pixel past its outline, where the depth reads the floor
// 1 m behind: those pixels are left out; with the gap test off they are drawn.
TEST(Reprojection, SplatPixelsOverTheBackgroundAreLeftOut) {
  const PinholeCamera camera = testing::vga_camera();
  cv::Mat depth(camera.height, camera.width, CV_16UC1, cv::Scalar(3000));
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      if (std::abs(u - 319.5) <= 105.0 && std::abs(v - 239.5) <= 78.75) depth.at<std::uint16_t>(v, u) = 2000;
    }
  }
  const cv::Mat background = depth == 3000;
  const auto outside = [&](const ReprojectionOptions& options) {
    const Reprojection r = reproject(plane_points(), camera, Pose::Identity(), options, depth, 1000.0);
    return cv::countNonZero(r.mask & background);
  };
  EXPECT_EQ(outside({.closing_radius = 0}), 0);
  EXPECT_GT(outside({.splat_depth_gap = 0.0, .closing_radius = 0}), 300);  // about a pixel round the 210 x 158 px outline
}

TEST(Reprojection, MeasuredDepthInFrontOccludes) {
  const PinholeCamera camera = testing::vga_camera();
  cv::Mat depth(camera.height, camera.width, CV_16UC1, cv::Scalar(2000));
  depth(cv::Rect(0, 0, 320, 480)).setTo(1000);  // a person at 1 m covers the left half
  const Reprojection r = reproject(plane_points(), camera, Pose::Identity(), {}, depth, 1000.0);
  EXPECT_EQ(cv::countNonZero(r.mask(cv::Rect(220, 170, 95, 140))), 0);
  EXPECT_EQ(cv::countNonZero(r.mask(cv::Rect(325, 170, 90, 140))), 90 * 140);
}

TEST(Reprojection, DepthBehindTheCloudRejectsIt) {
  const PinholeCamera camera = testing::vga_camera();
  cv::Mat depth(camera.height, camera.width, CV_16UC1, cv::Scalar(2000));
  depth(cv::Rect(0, 0, 320, 480)).setTo(3000);  // the camera sees a wall at 3 m through the cloud's left half
  const Reprojection r = reproject(plane_points(), camera, Pose::Identity(), {}, depth, 1000.0);
  EXPECT_EQ(cv::countNonZero(r.mask(cv::Rect(220, 170, 95, 140))), 0);
  EXPECT_EQ(cv::countNonZero(r.mask(cv::Rect(325, 170, 90, 140))), 90 * 140);
  // Without the see-through test only closer readings hide the cloud.
  const Reprojection kept = reproject(plane_points(), camera, Pose::Identity(), {.reject_seen_through = false}, depth, 1000.0);
  EXPECT_EQ(cv::countNonZero(kept.mask(cv::Rect(220, 170, 95, 140))), 95 * 140);
}

TEST(Reprojection, SmallDepthHolesAreFilledLargeOnesAreNot) {
  const PinholeCamera camera = testing::vga_camera();
  cv::Mat depth(camera.height, camera.width, CV_16UC1, cv::Scalar(2000));
  depth(cv::Rect(330, 200, 6, 6)).setTo(0);  // sensor dropout on the plane
  depth(cv::Rect(0, 0, 300, 480)).setTo(0);  // no reading at all: something too close to measure
  const Reprojection r = reproject(plane_points(), camera, Pose::Identity(), {}, depth, 1000.0);
  EXPECT_EQ(cv::countNonZero(r.mask(cv::Rect(330, 200, 6, 6))), 36);
  EXPECT_EQ(cv::countNonZero(r.mask(cv::Rect(220, 170, 70, 140))), 0);
  EXPECT_EQ(cv::countNonZero(r.mask(cv::Rect(300, 170, 110, 140))), 110 * 140);
}

TEST(Reprojection, GrazingSurfaceSurvivesTheDepthTest) {
  // A floor 1 m below the camera seen at a grazing angle: neighbouring points'
  // splats overlap with depths several centimetres apart.
  const PinholeCamera camera = testing::vga_camera();
  Points floor;
  for (int i = -60; i <= 60; ++i) {
    for (int j = 0; j <= 400; ++j) floor.emplace_back(0.01f * static_cast<float>(i), 1.0f, 2.0f + 0.01f * static_cast<float>(j));
  }
  cv::Mat depth(camera.height, camera.width, CV_32FC1, cv::Scalar(0.0f));
  for (int v = 0; v < camera.height; ++v) {
    const double y = (v - camera.cy) / camera.fy;  // ray (x, y, 1) meets y = 1 m at z = 1 / y
    if (y <= 0.0) continue;
    depth.row(v).setTo(static_cast<float>(1.0 / y));
  }
  const Reprojection r = reproject(floor, camera, Pose::Identity(), {}, depth);
  // Rows of the floor between z = 2.5 m and 5.5 m: 1 / z * fy + cy.
  const int top = static_cast<int>(camera.cy + camera.fy / 5.5) + 1, bottom = static_cast<int>(camera.cy + camera.fy / 2.5);
  const cv::Rect band(300, top, 40, bottom - top);
  EXPECT_GE(cv::countNonZero(r.mask(band)), 0.98 * band.area());
}

// The pipeline's masks come from reproject_mask, without the z-buffer: the same mask
// as reproject's, with each of the depth tests in play.
TEST(Reprojection, TheMaskAloneEqualsReprojectsMask) {
  const PinholeCamera camera = testing::vga_camera();
  cv::Mat depth(camera.height, camera.width, CV_16UC1, cv::Scalar(2000));
  depth(cv::Rect(0, 0, 200, 480)).setTo(1000);    // in front
  depth(cv::Rect(200, 0, 100, 480)).setTo(3000);  // seen through
  depth(cv::Rect(330, 200, 6, 6)).setTo(0);       // a hole
  Points points = plane_points();
  for (int i = 0; i < 40; ++i) points.emplace_back(0.01f * static_cast<float>(i), 0.0f, 1.5f + 0.01f * static_cast<float>(i));
  for (const cv::Mat& frame_depth : {cv::Mat(), depth}) {
    const cv::Mat alone = reproject_mask(points, camera, Pose::Identity(), {}, frame_depth, 1000.0);
    const Reprojection full = reproject(points, camera, Pose::Identity(), {}, frame_depth, 1000.0);
    ASSERT_GT(cv::countNonZero(alone), 0);
    EXPECT_EQ(cv::countNonZero(alone != full.mask), 0);
  }
}

TEST(Reprojection, CameraPoseMovesTheMask) {
  const PinholeCamera camera = testing::vga_camera();
  // Camera 0.2 m to the right: the plane shifts left by 525 * 0.2 / 2 = 52.5 px.
  const Pose cam_from_world = make_pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(-0.2, 0.0, 0.0));
  const cv::Rect box = cv::boundingRect(reproject(plane_points(), camera, cam_from_world).mask);
  EXPECT_NEAR(box.x, 319.5 - 105.0 - 52.5, 3.0);
  const Points behind = {Eigen::Vector3f(0.0f, 0.0f, -1.0f)};
  EXPECT_EQ(cv::countNonZero(reproject(behind, camera, Pose::Identity()).mask), 0);
  EXPECT_THROW(reproject(behind, camera, Pose::Identity(), {.point_spacing = 0.0}), ConfigError);
}

}  // namespace
}  // namespace orslam::recon
