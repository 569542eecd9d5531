#include <gtest/gtest.h>

#include <random>

#include "bow/descriptor.h"
#include "core/error.h"

namespace orslam::bow {
namespace {

Descriptor random_descriptor(std::mt19937_64& rng) { return {rng(), rng(), rng(), rng()}; }

TEST(Descriptor, HammingCountsDifferingBits) {
  const Descriptor zero{};
  Descriptor d{};
  EXPECT_EQ(hamming(zero, d), 0);
  d[0] = 0b1011;
  d[3] = std::uint64_t{1} << 63;
  EXPECT_EQ(hamming(zero, d), 4);
  EXPECT_EQ(hamming(d, zero), 4);
  const Descriptor ones{~0ull, ~0ull, ~0ull, ~0ull};
  EXPECT_EQ(hamming(zero, ones), 256);
}

TEST(Descriptor, MajorityCentroidMatchesBitByBitCount) {
  std::mt19937_64 rng(7);
  for (const std::size_t n : {1u, 2u, 3u, 10u, 300u, 1001u}) {  // 300 and 1001 cross the 255-count flush
    std::vector<Descriptor> all;
    for (std::size_t i = 0; i < n + 5; ++i) all.push_back(random_descriptor(rng));
    std::vector<std::uint32_t> members;
    for (std::uint32_t i = 5; i < n + 5; ++i) members.push_back(i);
    const Descriptor centroid = majority_centroid(all, members);
    for (int bit = 0; bit < 256; ++bit) {
      std::size_t set = 0;
      for (const std::uint32_t m : members) set += (all[m][bit / 64] >> (bit % 64)) & 1u;
      const bool expected = 2 * set >= n;  // DBoW2: at least half
      EXPECT_EQ(((centroid[bit / 64] >> (bit % 64)) & 1u) != 0, expected) << "n " << n << " bit " << bit;
    }
  }
}

TEST(Descriptor, RowsOfAnOrbMatrix) {
  cv::Mat m(2, 32, CV_8UC1, cv::Scalar(0));
  m.at<std::uint8_t>(1, 0) = 0x01;
  m.at<std::uint8_t>(1, 31) = 0x80;
  const Descriptor d = descriptor_from_row(m, 1);
  EXPECT_EQ(d[0], 1u);
  EXPECT_EQ(d[3], std::uint64_t{1} << 63);
  EXPECT_EQ(hamming(d, descriptor_from_row(m, 0)), 2);
  EXPECT_THROW(descriptor_from_row(cv::Mat(2, 16, CV_8UC1), 0), Error);
  EXPECT_THROW(check_descriptor_matrix(cv::Mat(2, 32, CV_32FC1), "test"), Error);
  EXPECT_NO_THROW(check_descriptor_matrix(cv::Mat(), "test"));
}

}  // namespace
}  // namespace orslam::bow
