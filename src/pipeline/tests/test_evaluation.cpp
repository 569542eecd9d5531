// Masks of frames that SLAM lost: without a pose nothing can be reprojected, so the
// pipeline hands on the frame's refined network mask, and that is what gets evaluated.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "geometry/testing/vga_camera.h"
#include "pipeline/evaluation.h"

namespace orslam::pipeline {
namespace {

TEST(Evaluation, LostFramesHandOnTheRefinedNetworkMask) {
  RigCameraStream stream;
  stream.camera.name = "op";
  stream.camera.intrinsics.camera = orslam::test::vga_camera();
  stream.frames.resize(6);
  for (std::size_t i = 0; i < stream.frames.size(); ++i) stream.frames[i].timestamp = 1.0 + 0.1 * static_cast<double>(i);
  CameraResult camera;  // no trajectory: every frame lost
  cv::Mat labels = cv::Mat::zeros(480, 640, CV_8UC1);
  cv::rectangle(labels, cv::Rect(100, 200, 300, 150), cv::Scalar(kOrTable), cv::FILLED);
  labels.at<std::uint8_t>(50, 50) = static_cast<std::uint8_t>(kOrTable);  // a speck the opening removes
  camera.network_labels[0] = RunLengthMask::pack(labels);
  PipelineOptions options;
  options.evaluation.dice_stride = 5;

  const std::vector<FrameMasks> masks = reproject_camera(stream, camera, nullptr, options);
  ASSERT_EQ(masks.size(), 2u);  // frames 0 and 5
  EXPECT_FALSE(masks[0].tracked);
  const cv::Mat slam = masks[0].slam.unpack();
  const cv::Mat table = slam == kOrTable;
  EXPECT_EQ(table.at<std::uint8_t>(275, 250), 255);
  EXPECT_EQ(table.at<std::uint8_t>(50, 50), 0);
  EXPECT_NEAR(cv::countNonZero(table), 300 * 150, 300 * 150 / 50);
  EXPECT_EQ(cv::countNonZero(masks[0].fused.unpack() != slam), 0);
  // Frame 5 was neither tracked nor segmented: nothing to hand on.
  EXPECT_EQ(cv::countNonZero(masks[1].slam.unpack()), 0);
}

// The share of fused points on the true surface (metrics.json's accuracy): a point
// counts when a truth point lies within the tolerance, however the truth is spread.
TEST(Evaluation, FractionWithinCountsPointsNearATruthPoint) {
  recon::Points truth;  // a 1 m square at z = 0, 4 mm apart
  for (int i = 0; i <= 250; ++i) {
    for (int j = 0; j <= 250; ++j) truth.emplace_back(0.004f * static_cast<float>(i), 0.004f * static_cast<float>(j), 0.0f);
  }
  // Above truth points at 5 and 9.9 mm (within 10 mm), 10.5 and 30 mm (not), and 5 mm
  // above the plane but 2 cm beyond its edge (not).
  const recon::Points points = {{0.4f, 0.4f, 0.005f}, {0.2f, 0.8f, -0.0099f}, {0.6f, 0.1f, 0.0105f}, {0.5f, 0.5f, 0.03f},
                                {1.02f, 0.5f, 0.005f}};
  EXPECT_DOUBLE_EQ(fraction_within(points, truth, 0.01), 2.0 / 5.0);
  EXPECT_DOUBLE_EQ(fraction_within(points, truth, 0.04), 5.0 / 5.0);  // 2 cm from the edge point (1.0, 0.5, 0)
  EXPECT_DOUBLE_EQ(fraction_within(points, truth, 0.001), 0.0);
  EXPECT_DOUBLE_EQ(fraction_within({}, truth, 0.01), 0.0);
  EXPECT_DOUBLE_EQ(fraction_within(points, {}, 0.01), 0.0);
}

}  // namespace
}  // namespace orslam::pipeline
