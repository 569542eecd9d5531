#include <gtest/gtest.h>

#include <filesystem>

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

TEST(Images, UncompressedPngsRoundTripExactly) {
  const auto dir = test::scratch_dir("images_stored");
  cv::RNG rng(3);
  cv::Mat grey(37, 53, CV_8UC1), colour(37, 53, CV_8UC3), depth(37, 53, CV_16UC1);
  for (cv::Mat* m : {&grey, &colour, &depth}) rng.fill(*m, cv::RNG::UNIFORM, 0, m->depth() == CV_16U ? 65536 : 256);
  for (const cv::Mat& image : {grey, colour, depth}) {
    write_png(dir / "stored.png", image, PngCompression::none);
    const cv::Mat back = cv::imread((dir / "stored.png").string(), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(back.type(), image.type());
    EXPECT_EQ(cv::norm(back, image, cv::NORM_INF), 0.0);
    // Stored: larger than the raw samples, unlike a compressed file of the same image.
    EXPECT_GT(std::filesystem::file_size(dir / "stored.png"), image.total() * image.elemSize());
  }
  // A region of a larger image (rows not contiguous) is written as itself.
  const cv::Mat region = colour(cv::Rect(5, 4, 20, 10));
  write_png(dir / "region.png", region, PngCompression::none);
  EXPECT_EQ(cv::norm(cv::imread((dir / "region.png").string(), cv::IMREAD_UNCHANGED), region, cv::NORM_INF), 0.0);
  EXPECT_THROW(write_png(dir / "no_such_dir_file" / "", grey, PngCompression::none), InputError);
}

}  // namespace
}  // namespace orslam
