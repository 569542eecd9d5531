#pragma once
// Fast reader for the PNGs write_png(..., PngCompression::none) writes (and any PNG of
// the same kind): 8-bit grey or RGB, or 16-bit grey, not interlaced, every zlib block
// stored and every row unfiltered. Such a file holds the samples as they are, so they
// are copied out directly (one read, one pass) instead of through libpng's
// per-row machinery: a 640x480 frame's RGB (as grey) and depth took 2.6-3.8 ms per frame
// in threaded demo runs through OpenCV, 1.2-1.3 ms this way.
// The zlib stream's Adler-32 is checked (it covers every sample); the IDAT chunks' CRCs,
// which cover the same bytes, are not.
#include <filesystem>
#include <optional>
#include <span>
#include <vector>

#include <opencv2/core.hpp>

namespace orslam {

// The whole file into `bytes` (callers reuse one buffer: a fresh allocation per frame
// costs page faults on every megabyte); false when it is not a readable regular file.
bool read_file_bytes(const std::filesystem::path& path, std::vector<unsigned char>& bytes);

// The image (CV_8UC1, CV_8UC3 in the file's RGB order, or CV_16UC1) from a file's bytes,
// or nullopt when they are not such a PNG (compressed, filtered, another format: decode
// them otherwise). Throws InputError naming `path` when they are such a PNG but
// truncated or corrupt.
std::optional<cv::Mat> decode_stored_png(std::span<const unsigned char> bytes, const std::filesystem::path& path);

}  // namespace orslam
