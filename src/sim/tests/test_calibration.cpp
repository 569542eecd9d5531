#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include <Eigen/Eigenvalues>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "io/images.h"
#include "io/rig.h"
#include "sim/tests/sim_test_data.h"

namespace orslam::sim {
namespace {

using testing::simulated;
using testing::small_options;

struct Capture {
  std::string id;
  Pose op_from_base;
};

std::vector<Capture> read_captures(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::vector<Capture> captures;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    Capture c;
    std::array<double, 7> tq{};
    s >> c.id;
    for (double& v : tq) s >> v;
    c.op_from_base = pose_from_array(tq);
    captures.push_back(c);
  }
  return captures;
}

// Checkerboard found by OpenCV, PnP board_from_cam against the truth.
struct PnpError {
  bool found = false;
  double translation = 0.0;  // m
  double rotation = 0.0;     // rad
};

PnpError pnp_error(const cv::Mat& bgr, const PinholeCamera& cam, const Pose& board_from_cam, double square) {
  PnpError e;
  cv::Mat gray;
  cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
  std::vector<cv::Point2f> corners;
  if (!cv::findChessboardCorners(gray, cv::Size(9, 6), corners, cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE)) {
    return e;
  }
  e.found = true;
  cv::cornerSubPix(gray, corners, cv::Size(4, 4), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-4));
  std::vector<cv::Point3f> object;
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 9; ++c) object.emplace_back(static_cast<float>(c * square), static_cast<float>(r * square), 0.0f);
  }
  // OpenCV may start at either end of the (180-degree symmetric) pattern.
  const Eigen::Vector2d first = cam.project(board_from_cam.inverse() * Eigen::Vector3d(0, 0, 0));
  if ((Eigen::Vector2d(corners.back().x, corners.back().y) - first).norm() <
      (Eigen::Vector2d(corners.front().x, corners.front().y) - first).norm()) {
    std::reverse(corners.begin(), corners.end());
  }
  cv::Mat K = (cv::Mat_<double>(3, 3) << cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1);
  cv::Mat rvec, tvec;
  cv::solvePnP(object, corners, K, cv::noArray(), rvec, tvec, false, cv::SOLVEPNP_ITERATIVE);
  cv::Mat R;
  cv::Rodrigues(rvec, R);
  Eigen::Matrix3d Re;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) Re(i, j) = R.at<double>(i, j);
  }
  const Pose cam_from_board = make_pose(Re, {tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2)});
  const Pose estimate = cam_from_board.inverse();
  e.translation = (estimate.translation() - board_from_cam.translation()).norm();
  e.rotation = rotation_angle(estimate.linear().transpose() * board_from_cam.linear());
  return e;
}

void check_calibration(const std::string& name, bool noise) {
  SimOptions o = small_options("calibration", 2, 640, 480);
  o.calibration_captures = 15;
  o.calibration_noise = noise;
  const auto& dir = simulated(name, o);
  const RigConfig rig = read_rig_yaml(dir / "rig.yaml");
  const RigGroundTruth& gt = *rig.ground_truth;
  ASSERT_TRUE(gt.board_from_base && gt.square_size);
  EXPECT_EQ(*gt.board_rows, 6);
  EXPECT_EQ(*gt.board_cols, 9);
  const std::vector<Capture> captures = read_captures(dir / "calibration" / "captures.txt");
  ASSERT_GE(captures.size(), 15u);
  int base_views = 0;
  std::vector<Eigen::Matrix3d> rotations;
  for (const Capture& c : captures) {
    for (const RigCamera& cam : rig.cameras) {
      const auto path = dir / "calibration" / cam.name / (c.id + ".png");
      const bool op = cam.mount == Mount::op;
      if (!std::filesystem::exists(path)) {
        EXPECT_FALSE(op) << "the OP camera must see the board in every capture: " << c.id;
        continue;
      }
      const Pose board_from_cam = op ? *gt.board_from_base * c.op_from_base.inverse() * gt.X_cam_op_from_op->inverse()
                                     : *gt.board_from_base * gt.Y_cam_base_from_base->inverse();
      if (op) rotations.push_back(board_from_cam.linear());
      base_views += op ? 0 : 1;
      const PnpError e = pnp_error(read_color_image(path), cam.intrinsics.camera, board_from_cam, *gt.square_size);
      ASSERT_TRUE(e.found) << path;
      EXPECT_LT(e.translation, 0.002) << path << " at " << board_from_cam.translation().norm() << " m";
      EXPECT_LT(e.rotation, 0.2 * M_PI / 180) << path << " at " << board_from_cam.translation().norm() << " m";
    }
  }
  EXPECT_GE(base_views, 3);
  // Rotations about different axes: relative rotation axes span 3D.
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (std::size_t i = 1; i < rotations.size(); ++i) {
    const Eigen::AngleAxisd aa(rotations[i] * rotations[0].transpose());
    scatter += aa.angle() * aa.angle() * aa.axis() * aa.axis().transpose();
  }
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvalues()(0), 0.01);
}

TEST(Calibration, PnpOnNoisyCapturesMatchesTheTruth) { check_calibration("calib_noisy", true); }
TEST(Calibration, PnpOnNoiseFreeCapturesMatchesTheTruth) { check_calibration("calib_clean", false); }

}  // namespace
}  // namespace orslam::sim
