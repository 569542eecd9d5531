#include "io/images.h"

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"

namespace orslam {
namespace {

std::string depth_name(int depth) {
  switch (depth) {
    case CV_8U: return "8-bit";
    case CV_16U: return "16-bit";
    case CV_32F: return "32-bit float";
    default: return fmt::format("cv depth {}", depth);
  }
}

cv::Mat read_checked(const std::filesystem::path& path, int width, int height) {
  if (!std::filesystem::exists(path)) throw InputError(path, "image not found");
  cv::Mat image = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  if (image.empty()) throw InputError(path, "not a readable image");
  if ((width > 0 && image.cols != width) || (height > 0 && image.rows != height)) {
    throw InputError(path, fmt::format("image is {}x{}, expected {}x{}", image.cols, image.rows, width, height));
  }
  return image;
}

void require(const std::filesystem::path& path, const cv::Mat& image, int depth, int channels, const char* what) {
  if (image.depth() != depth || image.channels() != channels) {
    throw InputError(path, fmt::format("{} image must be {} with {} channel(s), found {} with {}", what,
                                       depth_name(depth), channels, depth_name(image.depth()), image.channels()));
  }
}

}  // namespace

cv::Mat read_color_image(const std::filesystem::path& path, int width, int height) {
  cv::Mat image = read_checked(path, width, height);
  if (image.depth() != CV_8U) {
    throw InputError(path, fmt::format("colour image must be 8-bit, found {}", depth_name(image.depth())));
  }
  if (image.channels() == 1) cv::cvtColor(image, image, cv::COLOR_GRAY2BGR);
  if (image.channels() == 4) cv::cvtColor(image, image, cv::COLOR_BGRA2BGR);
  return image;
}

cv::Mat read_gray_image(const std::filesystem::path& path, int width, int height) {
  cv::Mat image = read_checked(path, width, height);
  if (image.depth() != CV_8U) {
    throw InputError(path, fmt::format("image must be 8-bit, found {}", depth_name(image.depth())));
  }
  if (image.channels() == 3) cv::cvtColor(image, image, cv::COLOR_BGR2GRAY);
  if (image.channels() == 4) cv::cvtColor(image, image, cv::COLOR_BGRA2GRAY);
  return image;
}

cv::Mat read_depth_image(const std::filesystem::path& path, int width, int height) {
  cv::Mat image = read_checked(path, width, height);
  require(path, image, CV_16U, 1, "depth");
  return image;
}

cv::Mat read_ir_image(const std::filesystem::path& path, int width, int height) {
  cv::Mat image = read_checked(path, width, height);
  require(path, image, CV_16U, 1, "IR");
  return image;
}

cv::Mat read_label_image(const std::filesystem::path& path, int width, int height) {
  cv::Mat image = read_checked(path, width, height);
  require(path, image, CV_8U, 1, "label");
  return image;
}

void write_png(const std::filesystem::path& path, const cv::Mat& image, PngCompression compression) {
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  const int level = compression == PngCompression::none ? 0 : 1;
  if (!cv::imwrite(path.string(), image, {cv::IMWRITE_PNG_COMPRESSION, level})) {
    throw InputError(path, "cannot be written");
  }
}

}  // namespace orslam
