#include <numbers>

#include <gtest/gtest.h>

#include "calib/board.h"
#include "calib/handeye.h"
#include "core/error.h"
#include "synthetic_rig.h"

namespace orslam::calib {
namespace {

TEST(Board, ParsesSizes) {
  const BoardSpec b = parse_board_size("9x6", 0.02);
  EXPECT_EQ(b.cols, 9);
  EXPECT_EQ(b.rows, 6);
  EXPECT_THROW(parse_board_size("9by6", 0.02), ConfigError);
  EXPECT_THROW(parse_board_size("1x6", 0.02), ConfigError);
  EXPECT_THROW(parse_board_size("9x6", -1.0), ConfigError);
  EXPECT_EQ(b.object_points()[10], Eigen::Vector3d(0.02, 0.02, 0.0));
}

TEST(Board, DetectsRenderedBoardAndRecoversItsPose) {
  const BoardSpec board{9, 6, 0.03};
  const PinholeCamera camera = testing::test_camera();
  for (double roll : {0.2, 3.0}) {  // the second view is upside down: corner order must stay canonical
    const Pose truth = testing::look_at_board(board, Eigen::Vector3d(0.3, -0.1, -0.7), roll);
    const auto corners = detect_board(testing::render_board(camera, truth, board), board);
    ASSERT_TRUE(corners.has_value());
    const BoardPose pose = estimate_board_pose(*corners, board, camera);
    EXPECT_LT(pose.rms_px, 0.1);
    const PoseResidual e = pose_error(pose.cam_from_board, truth);
    EXPECT_LT(e.rotation_deg, 0.05) << "roll " << roll;
    EXPECT_LT(e.translation_mm, 1.0) << "roll " << roll;
  }
}

TEST(Board, ReportsMissingBoard) {
  const cv::Mat blank(480, 640, CV_8U, cv::Scalar(128));
  EXPECT_FALSE(detect_board(blank, BoardSpec{}).has_value());
}

TEST(Board, PnpUsesDistortion) {
  const BoardSpec board{9, 6, 0.03};
  PinholeCamera camera = testing::test_camera();
  camera.distortion = {-0.2, 0.05, 0.001, -0.001, 0.0};
  const Pose truth = testing::look_at_board(board, Eigen::Vector3d(0.4, 0.2, -0.6), 0.3);
  std::vector<Eigen::Vector2d> corners;
  for (const Eigen::Vector3d& p : board.object_points()) corners.push_back(camera.project(truth * p));
  const BoardPose pose = estimate_board_pose(corners, board, camera);
  EXPECT_LT(pose.rms_px, 1e-6);
  EXPECT_LT(pose_error(pose.cam_from_board, truth).translation_mm, 1e-4);
}

}  // namespace
}  // namespace orslam::calib
