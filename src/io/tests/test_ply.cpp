#include <gtest/gtest.h>

#include "core/error.h"
#include "io/ply.h"
#include "test_util.h"

namespace orslam {
namespace {

TEST(Ply, BinaryRoundTripWithColorsAndLabels) {
  const auto dir = test::scratch_dir("ply");
  PointCloudData cloud;
  for (int i = 0; i < 10; ++i) {
    cloud.points.emplace_back(0.1f * i, -0.2f * i, 1.5f);
    cloud.colors.push_back({static_cast<std::uint8_t>(i), 2, 3});
    cloud.labels.push_back(static_cast<std::uint8_t>(i % 3));
  }
  write_ply(dir / "c.ply", cloud);
  const PointCloudData back = read_ply(dir / "c.ply");
  ASSERT_EQ(back.points.size(), 10u);
  EXPECT_EQ(back.points[7], cloud.points[7]);
  EXPECT_EQ(back.colors[9][0], 9);
  EXPECT_EQ(back.labels[5], 2);
}

TEST(Ply, ReadsAsciiAndReportsTruncation) {
  const auto dir = test::scratch_dir("ply_ascii");
  const auto good = test::write_file(dir / "a.ply",
                                     "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                                     "property float z\nend_header\n1 2 3\n4 5 6\n");
  EXPECT_FLOAT_EQ(read_ply(good).points[1].z(), 6.0f);
  const auto cut = test::write_file(dir / "t.ply",
                                    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                    "property float z\nend_header\n1 2 3\n");
  EXPECT_NE(test::input_error_of([&] { read_ply(cut); }).find("truncated"), std::string::npos);
}

}  // namespace
}  // namespace orslam
