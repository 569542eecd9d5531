#pragma once
// An 8-bit single-channel mask kept as runs of equal values in row-major order (a run
// may cross rows). `orslam run` keeps every evaluated frame's SLAM and fused masks
// until the evaluation writes them: as images that grew by 600 kB a frame per camera
// (1.55 GB peak on a two-minute two-camera sequence at 640x480); a table mask's runs
// take a few kB.
#include <cstddef>
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

namespace orslam {

class RunLengthMask {
 public:
  RunLengthMask() = default;  // an empty mask: unpack() gives an empty cv::Mat
  // Throws DegenerateInputError for anything but a CV_8UC1 image (any step).
  static RunLengthMask pack(const cv::Mat& mask);
  cv::Mat unpack() const;

  int rows() const { return rows_; }
  int cols() const { return cols_; }
  bool empty() const { return rows_ == 0 || cols_ == 0; }
  std::size_t runs() const { return values_.size(); }
  std::size_t bytes() const { return values_.capacity() * sizeof(std::uint8_t) + lengths_.capacity() * sizeof(std::uint32_t); }

 private:
  int rows_ = 0, cols_ = 0;
  std::vector<std::uint8_t> values_;
  std::vector<std::uint32_t> lengths_;  // one per value, each at least 1
};

}  // namespace orslam
