#pragma once
// 256-bit binary descriptors (ORB rows of 32 bytes) as four 64-bit words, so that
// the Hamming distance is four popcounts.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include <opencv2/core.hpp>

namespace orslam::bow {

using Descriptor = std::array<std::uint64_t, 4>;
inline constexpr std::size_t kDescriptorBytes = 32;

inline int hamming(const Descriptor& a, const Descriptor& b) {
  return __builtin_popcountll(a[0] ^ b[0]) + __builtin_popcountll(a[1] ^ b[1]) +
         __builtin_popcountll(a[2] ^ b[2]) + __builtin_popcountll(a[3] ^ b[3]);
}

// Row `row` of an N x 32 CV_8U matrix. Throws orslam::Error for another shape or type.
Descriptor descriptor_from_row(const cv::Mat& descriptors, int row);

// Checks that `descriptors` is empty or N x 32 CV_8UC1; throws orslam::Error naming `what` otherwise.
void check_descriptor_matrix(const cv::Mat& descriptors, const char* what);

// Majority-bit centroid as in DBoW2's FORB::meanValue: bit b is set when at least
// half of the descriptors have it set. `members` index into `all`; must not be empty.
Descriptor majority_centroid(std::span<const Descriptor> all, std::span<const std::uint32_t> members);

}  // namespace orslam::bow
