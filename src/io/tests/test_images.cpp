#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "core/error.h"
#include "io/images.h"
#include "test_util.h"

namespace orslam {
namespace {

TEST(Images, ChecksSizeAndBitDepth) {
  const auto dir = test::scratch_dir("images");
  const cv::Mat depth(48, 64, CV_16UC1, cv::Scalar(1234));
  write_png(dir / "depth.png", depth);
  EXPECT_EQ(read_depth_image(dir / "depth.png", 64, 48).at<std::uint16_t>(3, 4), 1234);
  EXPECT_NE(test::input_error_of([&] { read_depth_image(dir / "depth.png", 640, 480); }).find("image is 64x48, expected 640x480"),
            std::string::npos);
  const cv::Mat color(48, 64, CV_8UC3, cv::Scalar(1, 2, 3));
  write_png(dir / "color.png", color);
  EXPECT_NE(test::input_error_of([&] { read_depth_image(dir / "color.png"); }).find("depth image must be 16-bit"),
            std::string::npos);
  EXPECT_NE(test::input_error_of([&] { read_color_image(dir / "depth.png"); }).find("colour image must be 8-bit"),
            std::string::npos);
  EXPECT_NE(test::input_error_of([&] { read_label_image(dir / "nope.png"); }).find("nope.png: image not found"),
            std::string::npos);
  test::write_file(dir / "text.png", "not an image");
  EXPECT_NE(test::input_error_of([&] { read_ir_image(dir / "text.png"); }).find("not a readable image"),
            std::string::npos);
}

}  // namespace
}  // namespace orslam
