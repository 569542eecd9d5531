#pragma once
// Plain point-cloud data shared by the reconstruction kernels: points as
// std::vector<Eigen::Vector3f> (metres), normals in a parallel vector when present.
#include <vector>

#include <Eigen/Core>

#include "geometry/se3.h"

namespace orslam::recon {

using Points = std::vector<Eigen::Vector3f>;
using Normals = std::vector<Eigen::Vector3f>;

// Returns a_from_b * p for every p (points in frame b -> frame a).
Points transform_points(const Pose& a_from_b, const Points& points_b);
// Rotates normals with the rotation part of a_from_b.
Normals transform_normals(const Pose& a_from_b, const Normals& normals_b);

// to = from, reusing to's memory: when from outgrows it, to grows by half again rather
// than to from's exact size. A map's copies grow a little every keyframe, and a fresh
// allocation each time means fresh pages (~9 us each to fault in on a VM).
template <typename T>
void copy_reusing(std::vector<T>& to, const std::vector<T>& from) {
  if (to.capacity() < from.size()) to.reserve(from.size() + from.size() / 2);
  to.assign(from.begin(), from.end());
}

// Keeps the entries whose flag is non-zero (flags.size() == values.size()).
template <typename T>
std::vector<T> select(const std::vector<T>& values, const std::vector<std::uint8_t>& flags) {
  std::vector<T> kept;
  kept.reserve(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (flags[i]) kept.push_back(values[i]);
  }
  return kept;
}

// The same in place: no new allocation, for the per-keyframe arrays of the maps.
template <typename T>
void keep_flagged(std::vector<T>& values, const std::vector<std::uint8_t>& flags) {
  std::size_t kept = 0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (flags[i]) values[kept++] = values[i];
  }
  values.resize(kept);
}

}  // namespace orslam::recon
