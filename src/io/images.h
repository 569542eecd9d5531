#pragma once
// Image readers that check what they read. Each throws InputError naming the file
// when it is missing, not an image, of another size than expected (width/height 0
// = any) or of the wrong bit depth.
#include <filesystem>

#include <opencv2/core.hpp>

namespace orslam {

cv::Mat read_color_image(const std::filesystem::path& path, int width = 0, int height = 0);  // CV_8UC3 (BGR)
cv::Mat read_image(const std::filesystem::path& path);  // as stored: 8 or 16 bits, grey or colour (BGR)
cv::Mat read_gray_image(const std::filesystem::path& path, int width = 0, int height = 0);   // CV_8UC1
cv::Mat read_depth_image(const std::filesystem::path& path, int width = 0, int height = 0);  // CV_16UC1
cv::Mat read_ir_image(const std::filesystem::path& path, int width = 0, int height = 0);     // CV_16UC1
cv::Mat read_label_image(const std::filesystem::path& path, int width = 0, int height = 0);  // CV_8UC1

// zlib effort of a PNG. fast (level 1) suits images that compress well (labels,
// masks); none (stored, rows unfiltered) suits noisy sensor images, which level 1
// shrinks by only 30-45% but makes 5x slower to decode (640x480 RGB 8.5 -> 1.1 ms,
// depth 4.1 -> 0.8 ms): a cost every reader of a sequence pays on every frame.
enum class PngCompression { fast, none };

// PNG writer that creates parent folders and throws InputError on failure.
void write_png(const std::filesystem::path& path, const cv::Mat& image, PngCompression compression = PngCompression::fast);

}  // namespace orslam
