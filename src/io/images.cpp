#include "io/images.h"

#include <csetjmp>
#include <cstdio>

#include <fmt/format.h>
#include <png.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "io/stored_png.h"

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

// cv::cvtColor into a new image. In place (src == dst), a loop of reads of a TUM 640x480
// colour PNG as grey took 11-14 ms per read instead of 6 (the freed source's pages).
cv::Mat converted(const cv::Mat& image, int code) {
  cv::Mat out;
  cv::cvtColor(image, out, code);
  return out;
}

// The image with colours in BGR order; in the file's order when rgb_order is given,
// set to whether that is RGB (a stored PNG) rather than BGR.
cv::Mat read_checked(const std::filesystem::path& path, int width, int height, bool* rgb_order = nullptr) {
  if (!std::filesystem::exists(path)) throw InputError(path, "image not found");
  thread_local std::vector<unsigned char> bytes;
  if (!read_file_bytes(path, bytes)) throw InputError(path, "cannot be read");
  cv::Mat image;
  bool rgb = false;
  if (std::optional<cv::Mat> stored = decode_stored_png(bytes, path)) {
    image = std::move(*stored);
    rgb = image.channels() == 3;
  } else {
    image = bytes.empty() ? cv::Mat() : cv::imdecode(cv::Mat(1, static_cast<int>(bytes.size()), CV_8UC1, bytes.data()), cv::IMREAD_UNCHANGED);
    if (image.empty()) throw InputError(path, "not a readable image");
  }
  if ((width > 0 && image.cols != width) || (height > 0 && image.rows != height)) {
    throw InputError(path, fmt::format("image is {}x{}, expected {}x{}", image.cols, image.rows, width, height));
  }
  if (rgb && rgb_order == nullptr) {
    image = converted(image, cv::COLOR_RGB2BGR);
    rgb = false;
  }
  if (rgb_order != nullptr) *rgb_order = rgb;
  return image;
}

void require(const std::filesystem::path& path, const cv::Mat& image, int depth, int channels, const char* what) {
  if (image.depth() != depth || image.channels() != channels) {
    throw InputError(path, fmt::format("{} image must be {} with {} channel(s), found {} with {}", what,
                                       depth_name(depth), channels, depth_name(image.depth()), image.channels()));
  }
}

}  // namespace

cv::Mat read_image(const std::filesystem::path& path) { return read_checked(path, 0, 0); }

cv::Mat read_color_image(const std::filesystem::path& path, int width, int height) {
  cv::Mat image = read_checked(path, width, height);
  if (image.depth() != CV_8U) {
    throw InputError(path, fmt::format("colour image must be 8-bit, found {}", depth_name(image.depth())));
  }
  if (image.channels() == 1) image = converted(image, cv::COLOR_GRAY2BGR);
  if (image.channels() == 4) image = converted(image, cv::COLOR_BGRA2BGR);
  return image;
}

cv::Mat read_gray_image(const std::filesystem::path& path, int width, int height) {
  bool rgb = false;
  cv::Mat image = read_checked(path, width, height, &rgb);
  if (image.depth() != CV_8U) {
    throw InputError(path, fmt::format("image must be 8-bit, found {}", depth_name(image.depth())));
  }
  if (image.channels() == 3) image = converted(image, rgb ? cv::COLOR_RGB2GRAY : cv::COLOR_BGR2GRAY);
  if (image.channels() == 4) image = converted(image, cv::COLOR_BGRA2GRAY);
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

namespace {

// A PNG with stored zlib blocks and unfiltered rows, through libpng (OpenCV's writer
// always filters rows, which the reader then has to undo). 8-bit grey or BGR, 16-bit
// grey. No C++ objects live here: libpng reports errors by longjmp.
bool write_stored_png(const char* path, const cv::Mat& image) {
  FILE* file = std::fopen(path, "wb");
  if (file == nullptr) return false;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png != nullptr ? png_create_info_struct(png) : nullptr;
  if (info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(file);
    return false;
  }
  png_init_io(png, file);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_NONE);
  png_set_compression_level(png, 0);
  const int bit_depth = image.depth() == CV_16U ? 16 : 8;
  const int colour = image.channels() == 3 ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_GRAY;
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.cols), static_cast<png_uint_32>(image.rows), bit_depth, colour,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  if (bit_depth == 16) png_set_swap(png);  // PNG stores 16-bit samples big-endian
  if (colour == PNG_COLOR_TYPE_RGB) png_set_bgr(png);
  for (int r = 0; r < image.rows; ++r) png_write_row(png, image.ptr<png_byte>(r));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return std::fclose(file) == 0;
}

}  // namespace

void write_png(const std::filesystem::path& path, const cv::Mat& image, PngCompression compression) {
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  const bool stored_kind = image.type() == CV_8UC1 || image.type() == CV_8UC3 || image.type() == CV_16UC1;
  if (compression == PngCompression::none && stored_kind) {
    if (!write_stored_png(path.string().c_str(), image)) throw InputError(path, "cannot be written");
    return;
  }
  const int level = compression == PngCompression::none ? 0 : 1;
  if (!cv::imwrite(path.string(), image, {cv::IMWRITE_PNG_COMPRESSION, level})) {
    throw InputError(path, "cannot be written");
  }
}

}  // namespace orslam
