#pragma once
// PLY point clouds (binary little-endian on write; ASCII and binary little-endian
// on read): x y z as float, optional red green blue (uchar) and label (uchar).
#include <cstdint>
#include <filesystem>
#include <vector>

#include <Eigen/Core>

namespace orslam {

struct PointCloudData {
  std::vector<Eigen::Vector3f> points;
  std::vector<Eigen::Matrix<std::uint8_t, 3, 1>> colors;  // empty or one per point
  std::vector<std::uint8_t> labels;                       // empty or one per point
};

void write_ply(const std::filesystem::path& path, const PointCloudData& cloud);
// Throws InputError on a missing file, an unsupported format or a truncated body.
PointCloudData read_ply(const std::filesystem::path& path);

}  // namespace orslam
