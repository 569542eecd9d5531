#include <gtest/gtest.h>

#include "core/error.h"
#include "io/trajectory.h"
#include "test_util.h"

namespace orslam {
namespace {

using test::input_error_of;
using test::scratch_dir;
using test::write_file;

TEST(Trajectory, ReadsCommentsBlankLinesAndCommaSeparators) {
  const auto dir = scratch_dir("traj_read");
  const auto path = write_file(dir / "t.txt",
                               "# ground truth\n\n1.0 1 2 3 0 0 0 1\n1.5,4,5,6,0,0,0.7071067811865476,0.7071067811865476\n");
  const Trajectory t = read_trajectory(path);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_DOUBLE_EQ(t[1].timestamp, 1.5);
  EXPECT_NEAR(t[1].pose.translation().z(), 6.0, 1e-15);
  EXPECT_NEAR(rotation_angle(t[1].pose.linear()), M_PI / 2, 1e-12);
}

TEST(Trajectory, WriteReadRoundTripIsExact) {
  const auto dir = scratch_dir("traj_roundtrip");
  Trajectory t;
  for (int i = 0; i < 20; ++i) {
    Vector6d xi;
    xi << 0.1 * i, -0.3 / (i + 1), 1e-9 * i, 0.01 * i, 0.2, -0.05 * i;
    t.push_back({1305031102.175304 + i / 30.0, se3_exp(xi)});
  }
  write_trajectory(dir / "sub" / "t.txt", t);
  const Trajectory back = read_trajectory(dir / "sub" / "t.txt");
  ASSERT_EQ(back.size(), t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    EXPECT_EQ(back[i].timestamp, t[i].timestamp);
    EXPECT_LT((back[i].pose.matrix() - t[i].pose.matrix()).norm(), 1e-15);
  }
}

TEST(Trajectory, MalformedInputNamesFileLineAndProblem) {
  const auto dir = scratch_dir("traj_bad");
  EXPECT_NE(input_error_of([&] { read_trajectory(dir / "missing.txt"); }).find("missing.txt: file not found"),
            std::string::npos);
  const auto cols = write_file(dir / "cols.txt", "1 0 0 0 0 0 0 1\n2 0 0 0 0 0 1\n");
  EXPECT_NE(input_error_of([&] { read_trajectory(cols); }).find("cols.txt:2: expected 8 columns"), std::string::npos);
  const auto number = write_file(dir / "num.txt", "1 0 0 x 0 0 0 1\n");
  EXPECT_NE(input_error_of([&] { read_trajectory(number); }).find("num.txt:1: bad number 'x' in column 4"),
            std::string::npos);
  const auto dup = write_file(dir / "dup.txt", "1 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n");
  EXPECT_NE(input_error_of([&] { read_trajectory(dup); }).find("dup.txt:2: timestamp 1 is equal to"),
            std::string::npos);
  const auto back = write_file(dir / "back.txt", "2 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n");
  EXPECT_NE(input_error_of([&] { read_trajectory(back); }).find("back.txt:2: timestamp 1 is before"),
            std::string::npos);
  const auto zero_q = write_file(dir / "q.txt", "1 0 0 0 0 0 0 0\n");
  EXPECT_NE(input_error_of([&] { read_trajectory(zero_q); }).find("q.txt:1: quaternion has zero norm"),
            std::string::npos);
}

TEST(Trajectory, InterpolatesBetweenNeighbours) {
  Trajectory t = {{0.0, make_pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 0))},
                  {1.0, make_pose(so3_exp(Eigen::Vector3d(0, 0, 0.4)), Eigen::Vector3d(1, 0, 0))}};
  Pose p;
  ASSERT_TRUE(interpolate_pose(t, 0.25, p));
  EXPECT_NEAR(p.translation().x(), 0.25, 1e-12);
  EXPECT_NEAR(rotation_angle(p.linear()), 0.1, 1e-12);
  EXPECT_FALSE(interpolate_pose(t, 1.5, p));
  EXPECT_TRUE(interpolate_pose(t, 1.01, p, 0.02));
}

}  // namespace
}  // namespace orslam
