#pragma once
// Binary descriptor matching utilities: Hamming distance, brute-force matching with
// the ratio test, and the rotation-consistency histogram of ORB-SLAM's matcher.
#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <vector>

#include <opencv2/core.hpp>

namespace orslam::features {

inline constexpr int kDescriptorBytes = 32;
inline constexpr int kMatchThresholdHigh = 100;  // ORB-SLAM TH_HIGH
inline constexpr int kMatchThresholdLow = 50;    // ORB-SLAM TH_LOW

// Hamming distance of two 256-bit descriptors.
inline int descriptor_distance(const std::uint8_t* a, const std::uint8_t* b) {
  int d = 0;
  for (int i = 0; i < kDescriptorBytes; i += 8) {
    std::uint64_t x = 0, y = 0;
    std::memcpy(&x, a + i, 8);
    std::memcpy(&y, b + i, 8);
    d += std::popcount(x ^ y);
  }
  return d;
}
inline int descriptor_distance(const cv::Mat& a, int row_a, const cv::Mat& b, int row_b) {
  return descriptor_distance(a.ptr<std::uint8_t>(row_a), b.ptr<std::uint8_t>(row_b));
}

struct DescriptorMatch {
  int query = -1;
  int train = -1;
  int distance = 0;
};

// For every query row (restricted to query_rows when not empty), the nearest train row
// (restricted to train_rows when not empty) with distance <= max_distance and
// best < ratio * second best. Mutual best matches only: a train row is used once.
std::vector<DescriptorMatch> match_brute_force(const cv::Mat& query, const cv::Mat& train, int max_distance,
                                               double ratio, const std::vector<int>& query_rows = {},
                                               const std::vector<int>& train_rows = {});

// Row groups to compare: query rows against train rows, e.g. the descriptors under
// one vocabulary node in each image (ORB-SLAM's SearchByBoW).
struct RowGroup {
  std::vector<int> query_rows, train_rows;
};

// match_brute_force within each group only: a query row's best and second best are
// taken among its group's train rows. Every train row should lie in at most one
// group; a train row is used once over all groups.
std::vector<DescriptorMatch> match_within_groups(const cv::Mat& query, const cv::Mat& train, int max_distance,
                                                 double ratio, const std::vector<RowGroup>& groups);

// Rotation consistency (ORB-SLAM): histogram of angle differences (degrees) with
// `bins` bins; returns the indices into `angle_differences` whose bin is not one of
// the three most populated (a bin counts only when it has > 10% of the largest).
std::vector<int> rotation_inconsistent(const std::vector<float>& angle_differences, int bins = 30);

// The descriptor that has the least median distance to the others (ORB-SLAM's
// distinctive descriptor of a map point). Returns the row index in `descriptors`.
int most_central_descriptor(const std::vector<const std::uint8_t*>& descriptors);

}  // namespace orslam::features
