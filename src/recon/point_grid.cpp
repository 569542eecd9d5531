#include "recon/point_grid.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <fmt/format.h>

#include "core/error.h"

namespace orslam::recon {
namespace {

// nearest() reads up to (2 reach + 1)^3 cells: wider searches want larger cells.
constexpr int kMaxNearestReach = 8;

}  // namespace

PointGrid::PointGrid(const Points& points, float cell_size_) : cell_size(cell_size_) {
  const float inverse = 1.0f / cell_size;
  const std::size_t n = points.size();
  index.reserve(n / 4);
  std::vector<std::uint32_t> cell_of(n);
  std::vector<std::uint32_t> counts;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3i c = voxel_coordinates(points[i], inverse);
    const auto next = static_cast<std::uint32_t>(cells.size());
    const std::uint32_t id = index.insert(pack_voxel(c), next);
    if (id == next) {
      cells.push_back(c);
      counts.push_back(0);
    }
    ++counts[id];
    cell_of[i] = id;
  }
  begin.assign(cells.size() + 1, 0);
  for (std::size_t c = 0; c < counts.size(); ++c) begin[c + 1] = begin[c] + counts[c];
  std::vector<std::uint32_t> fill(begin.begin(), begin.end() - 1);
  order.resize(n);
  for (std::size_t i = 0; i < n; ++i) order[fill[cell_of[i]]++] = static_cast<std::uint32_t>(i);
  xs.resize(n);
  ys.resize(n);
  zs.resize(n);
  for (std::size_t j = 0; j < n; ++j) {
    const Eigen::Vector3f& p = points[order[j]];
    xs[j] = p.x();
    ys[j] = p.y();
    zs[j] = p.z();
  }
}

bool PointGrid::nearest(const Eigen::Vector3f& query, float max_distance, std::uint32_t& nearest_index,
                        float& squared_distance) const {
  const float inverse = 1.0f / cell_size;
  const float reach_cells = std::ceil(max_distance * inverse);
  if (!(reach_cells <= static_cast<float>(kMaxNearestReach))) {
    throw DegenerateInputError(fmt::format("PointGrid::nearest: max_distance {} spans more than {} cells of {}", max_distance,
                                           kMaxNearestReach, cell_size));
  }
  if (order.empty() || !(max_distance >= 0.0f)) return false;
  const int reach = static_cast<int>(reach_cells);
  const Eigen::Vector3i home = voxel_coordinates(query, inverse);
  // Per axis and offset, the distance from the query to that slab of cells: with the
  // query's own cell read first, most other cells lie farther than its best match.
  std::array<std::array<float, 2 * kMaxNearestReach + 1>, 3> slab{};
  for (int a = 0; a < 3; ++a) {
    const float f = std::clamp(query[a] * inverse - static_cast<float>(home[a]), 0.0f, 1.0f);
    for (int d = -reach; d <= reach; ++d) {
      const float gap = d > 0 ? static_cast<float>(d) - f : d < 0 ? static_cast<float>(-d - 1) + f : 0.0f;
      const float e = std::max(0.0f, gap - kBorderPad) * cell_size;
      slab[a][d + reach] = e * e;
    }
  }
  float best = max_distance * max_distance;
  bool found = false;
  const auto scan = [&](const Eigen::Vector3i& cell) {
    const std::uint32_t c = index.find(pack_voxel(cell));
    if (c == VoxelIndex::kNone) return;
    for (std::uint32_t j = begin[c]; j < begin[c + 1]; ++j) {
      const float ex = xs[j] - query.x(), ey = ys[j] - query.y(), ez = zs[j] - query.z();
      const float d2 = ex * ex + ey * ey + ez * ez;
      if (d2 <= best) best = d2, nearest_index = order[j], found = true;
    }
  };
  scan(home);
  for (int dx = -reach; dx <= reach; ++dx) {
    for (int dy = -reach; dy <= reach; ++dy) {
      const float partial = slab[0][dx + reach] + slab[1][dy + reach];
      if (partial > best) continue;
      for (int dz = -reach; dz <= reach; ++dz) {
        if ((dx | dy | dz) == 0 || partial + slab[2][dz + reach] > best) continue;
        scan(home + Eigen::Vector3i(dx, dy, dz));
      }
    }
  }
  if (found) squared_distance = best;
  return found;
}

}  // namespace orslam::recon
