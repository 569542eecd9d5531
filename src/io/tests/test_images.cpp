#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <zlib.h>

#include "core/error.h"
#include "io/images.h"
#include "io/stored_png.h"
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
  EXPECT_NE(test::input_error_of([&] { read_label_image(dir); }).find("cannot be read"), std::string::npos);
  test::write_file(dir / "text.png", "not an image");
  EXPECT_NE(test::input_error_of([&] { read_ir_image(dir / "text.png"); }).find("not a readable image"),
            std::string::npos);
}

// Noise images of the three kinds write_png stores: grey, colour (BGR), 16-bit depth.
std::array<cv::Mat, 3> noise_images(int rows, int cols, std::uint64_t seed) {
  cv::RNG rng(seed);
  std::array<cv::Mat, 3> images{cv::Mat(rows, cols, CV_8UC1), cv::Mat(rows, cols, CV_8UC3), cv::Mat(rows, cols, CV_16UC1)};
  for (cv::Mat& m : images) rng.fill(m, cv::RNG::UNIFORM, 0, m.depth() == CV_16U ? 65536 : 256);
  return images;
}

TEST(Images, UncompressedPngsRoundTripExactly) {
  const auto dir = test::scratch_dir("images_stored");
  const auto [grey, colour, depth] = noise_images(37, 53, 3);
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

std::optional<cv::Mat> stored_png_of(const std::filesystem::path& path) {
  std::vector<unsigned char> bytes;
  EXPECT_TRUE(read_file_bytes(path, bytes)) << path;
  return decode_stored_png(bytes, path);
}

// 300x200 depth is 120 kB: 4 stored blocks spread over 15 IDAT chunks, which the reader
// follows across the chunk boundaries.
TEST(StoredPng, ReadsWhatWritePngStoresAsOpenCvDoes) {
  const auto dir = test::scratch_dir("stored_png");
  const auto [grey, colour, depth] = noise_images(200, 300, 5);
  for (const cv::Mat& image : {grey, colour, depth}) {
    write_png(dir / "stored.png", image, PngCompression::none);
    const std::optional<cv::Mat> read = stored_png_of(dir / "stored.png");
    ASSERT_TRUE(read.has_value());
    cv::Mat expected = image;
    if (image.channels() == 3) cv::cvtColor(image, expected, cv::COLOR_BGR2RGB);  // the file's order
    ASSERT_EQ(read->type(), expected.type());
    EXPECT_EQ(cv::norm(*read, expected, cv::NORM_INF), 0.0);
  }
  // The readers give what OpenCV's decoder gives.
  write_png(dir / "colour.png", colour, PngCompression::none);
  EXPECT_EQ(cv::norm(read_color_image(dir / "colour.png"), colour, cv::NORM_INF), 0.0);
  cv::Mat colour_as_grey;
  cv::cvtColor(colour, colour_as_grey, cv::COLOR_BGR2GRAY);
  EXPECT_EQ(cv::norm(read_gray_image(dir / "colour.png"), colour_as_grey, cv::NORM_INF), 0.0);
  write_png(dir / "depth.png", depth, PngCompression::none);
  EXPECT_EQ(cv::norm(read_depth_image(dir / "depth.png", 300, 200), depth, cv::NORM_INF), 0.0);
}

TEST(StoredPng, LeavesOtherImagesToOpenCv) {
  const auto dir = test::scratch_dir("stored_png_other");
  cv::Mat labels(40, 60, CV_8UC1, cv::Scalar(2));
  labels(cv::Rect(10, 10, 20, 20)).setTo(1);
  write_png(dir / "compressed.png", labels, PngCompression::fast);
  EXPECT_FALSE(stored_png_of(dir / "compressed.png").has_value());
  EXPECT_EQ(cv::norm(read_label_image(dir / "compressed.png"), labels, cv::NORM_INF), 0.0);
  // OpenCV's own level-0 writer filters its rows.
  cv::imwrite((dir / "filtered.png").string(), labels, {cv::IMWRITE_PNG_COMPRESSION, 0});
  EXPECT_FALSE(stored_png_of(dir / "filtered.png").has_value());
  EXPECT_EQ(cv::norm(read_label_image(dir / "filtered.png"), labels, cv::NORM_INF), 0.0);
  test::write_file(dir / "text.png", "not an image at all, but long enough to look at");
  EXPECT_FALSE(stored_png_of(dir / "text.png").has_value());
}

TEST(StoredPng, CorruptFilesAreErrorsNamingTheFile) {
  const auto dir = test::scratch_dir("stored_png_corrupt");
  cv::Mat depth(48, 64, CV_16UC1);
  cv::RNG(7).fill(depth, cv::RNG::UNIFORM, 0, 65536);
  write_png(dir / "depth.png", depth, PngCompression::none);
  std::ifstream in(dir / "depth.png", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::string flipped = bytes;
  flipped[bytes.size() / 2] = static_cast<char>(flipped[bytes.size() / 2] ^ 0x10);  // one sample's bit
  test::write_file(dir / "flipped.png", flipped);
  EXPECT_NE(test::input_error_of([&] { read_depth_image(dir / "flipped.png"); }).find("flipped.png: corrupt PNG: image data checksum"),
            std::string::npos);
  // A header claiming 60000 x 60000 pixels (CRC fixed up): truncated, not a 7 GB buffer.
  std::string forged = bytes;
  const unsigned char huge[8] = {0, 0, 0xEA, 0x60, 0, 0, 0xEA, 0x60};
  std::copy(huge, huge + 8, forged.begin() + 16);
  const auto crc = static_cast<std::uint32_t>(crc32(0, reinterpret_cast<const unsigned char*>(forged.data()) + 12, 17));
  for (int b = 0; b < 4; ++b) forged[29 + b] = static_cast<char>((crc >> (24 - 8 * b)) & 0xFF);
  test::write_file(dir / "forged.png", forged);
  EXPECT_NE(test::input_error_of([&] { read_depth_image(dir / "forged.png"); }).find("forged.png: corrupt PNG: truncated"),
            std::string::npos);
  test::write_file(dir / "truncated.png", bytes.substr(0, bytes.size() / 2));
  EXPECT_NE(test::input_error_of([&] { read_depth_image(dir / "truncated.png"); }).find("truncated.png: corrupt PNG: truncated"),
            std::string::npos);
}

}  // namespace
}  // namespace orslam
