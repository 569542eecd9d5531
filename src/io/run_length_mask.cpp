#include "io/run_length_mask.h"

#include <algorithm>
#include <cstring>

#include <fmt/format.h>

#include "core/error.h"

namespace orslam {

RunLengthMask RunLengthMask::pack(const cv::Mat& mask) {
  if (mask.empty()) return {};
  if (mask.type() != CV_8UC1) {
    throw DegenerateInputError(fmt::format("run-length mask: a {}-channel image of depth {}, expected 8-bit single-channel",
                                           mask.channels(), mask.depth()));
  }
  RunLengthMask packed;
  packed.rows_ = mask.rows;
  packed.cols_ = mask.cols;
  for (int r = 0; r < mask.rows; ++r) {
    const std::uint8_t* p = mask.ptr<std::uint8_t>(r);
    const std::uint8_t* const end = p + mask.cols;
    while (p != end) {
      const std::uint8_t value = *p;
      const std::uint8_t* const run_end = std::find_if(p, end, [value](std::uint8_t v) { return v != value; });
      const auto length = static_cast<std::uint32_t>(run_end - p);
      if (!packed.values_.empty() && packed.values_.back() == value) {
        packed.lengths_.back() += length;  // the run goes on from the row before
      } else {
        packed.values_.push_back(value);
        packed.lengths_.push_back(length);
      }
      p = run_end;
    }
  }
  packed.values_.shrink_to_fit();
  packed.lengths_.shrink_to_fit();
  return packed;
}

cv::Mat RunLengthMask::unpack() const {
  if (empty()) return {};
  cv::Mat mask(rows_, cols_, CV_8UC1);  // continuous: the runs fill it front to back
  std::uint8_t* p = mask.data;
  for (std::size_t i = 0; i < values_.size(); ++i) {
    std::memset(p, values_[i], lengths_[i]);
    p += lengths_[i];
  }
  return mask;
}

}  // namespace orslam
