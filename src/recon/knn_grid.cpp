#include "recon/knn_grid.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <mutex>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "recon/kdtree.h"
#include "recon/voxel_hash.h"

namespace orslam::recon {
namespace {

// Cells searched on each side of a point's cell, first and at most (for points near
// edges, before the k-d tree), and the cell in typical k-th distances: both blocks cover
// 1.4 typical k-th distances. A cell holds about 0.16 k points of a surface in the fine
// block and 0.6 k in the coarse one; below kFineFrom the fine block's 125 hash look-ups
// per cell (80 per point at k = 10) cost more than the coarse block's extra candidates.
struct BlockShape {
  int reach, max_reach;
  float cell_factor;
};
constexpr BlockShape kFine{2, 4, 0.7f};
constexpr BlockShape kCoarse{1, 2, 1.4f};
constexpr std::size_t kFineFrom = 32;
constexpr int kBins = 64;  // histogram bins of the distance selection
constexpr float kNearReach = 1.25f;  // first search radius, in typical k-th distances

// Median k-th neighbour distance of a few evenly spread samples, by brute force.
float typical_kth_distance(const Points& points, std::size_t k) {
  const std::size_t n = points.size();
  const std::size_t samples = std::min<std::size_t>(n, 12);
  std::vector<float> kth;
  std::vector<float> d2(n);
  for (std::size_t s = 0; s < samples; ++s) {
    const std::size_t i = s * n / samples;
    for (std::size_t j = 0; j < n; ++j) d2[j] = (points[j] - points[i]).squaredNorm();
    d2[i] = std::numeric_limits<float>::infinity();
    std::nth_element(d2.begin(), d2.begin() + static_cast<std::ptrdiff_t>(k - 1), d2.end());
    kth.push_back(std::sqrt(d2[k - 1]));
  }
  std::nth_element(kth.begin(), kth.begin() + static_cast<std::ptrdiff_t>(kth.size() / 2), kth.end());
  return kth[kth.size() / 2];
}

struct Grid {
  float cell_size = 0.0f;
  VoxelIndex index;
  std::vector<Eigen::Vector3i> cells;       // cell coordinates per cell id
  std::vector<std::uint32_t> begin;         // CSR offsets into order, size cells + 1
  std::vector<std::uint32_t> order;         // point ids sorted by cell
  std::vector<float> xs, ys, zs;            // coordinates in `order`
};

Grid build_grid(const Points& points, float cell_size) {
  Grid grid;
  grid.cell_size = cell_size;
  const float inverse = 1.0f / cell_size;
  const std::size_t n = points.size();
  grid.index.reserve(n / 4);
  std::vector<std::uint32_t> cell_of(n);
  std::vector<std::uint32_t> counts;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3i c = voxel_coordinates(points[i], inverse);
    const auto next = static_cast<std::uint32_t>(grid.cells.size());
    const std::uint32_t id = grid.index.insert(pack_voxel(c), next);
    if (id == next) {
      grid.cells.push_back(c);
      counts.push_back(0);
    }
    ++counts[id];
    cell_of[i] = id;
  }
  grid.begin.assign(grid.cells.size() + 1, 0);
  for (std::size_t c = 0; c < counts.size(); ++c) grid.begin[c + 1] = grid.begin[c] + counts[c];
  std::vector<std::uint32_t> fill(grid.begin.begin(), grid.begin.end() - 1);
  grid.order.resize(n);
  for (std::size_t i = 0; i < n; ++i) grid.order[fill[cell_of[i]]++] = static_cast<std::uint32_t>(i);
  grid.xs.resize(n);
  grid.ys.resize(n);
  grid.zs.resize(n);
  for (std::size_t j = 0; j < n; ++j) {
    const Eigen::Vector3f& p = points[grid.order[j]];
    grid.xs[j] = p.x();
    grid.ys[j] = p.y();
    grid.zs[j] = p.z();
  }
  return grid;
}

// Selects the k nearest of n candidates whose squared distances all lie in [0, limit),
// by a histogram of d2: the bin holding the k-th distance is found by counting, only its
// few entries are sorted. Much cheaper than nth_element over all candidates. With
// first > 0 the first `first` results are the nearest ones (unordered among themselves).
class NearestSelector {
 public:
  NearestSelector(std::size_t k, std::size_t first) : k_(k), first_(first) {}

  // Writes k ids and squared distances to out_id, out_d2 (n >= k).
  void select(const float* d2, const std::uint32_t* id, std::size_t n, float limit, std::uint32_t* out_id, float* out_d2) {
    const float scale = static_cast<float>(kBins) / limit;
    bins_.resize(n);
    std::array<std::uint32_t, kBins> histogram{};
    for (std::size_t q = 0; q < n; ++q) {
      const int b = std::min(kBins - 1, static_cast<int>(d2[q] * scale));
      bins_[q] = static_cast<std::uint8_t>(b);
      ++histogram[static_cast<std::size_t>(b)];
    }
    int kth_bin = kBins - 1, first_bin = -1;  // the bins of the k-th and the first-th distance
    std::size_t below = 0, below_first = 0;
    for (int b = 0; b < kBins; ++b) {
      const std::size_t here = histogram[static_cast<std::size_t>(b)];
      if (first_bin < 0 && first_ > 0 && below + here >= first_) first_bin = b, below_first = below;
      if (below + here >= k_) {
        kth_bin = b;
        break;
      }
      below += here;
    }
    // Three groups in place: bins before first_bin (all among the first), first_bin's
    // (partially sorted: its nearest complete them, the rest follow), then the bins up
    // to the k-th's (whose bin is partially sorted as well).
    const bool split = first_bin >= 0 && first_bin < kth_bin;
    const int front_limit = split ? first_bin : kth_bin;
    std::size_t front = 0, back = split ? below_first + histogram[static_cast<std::size_t>(first_bin)] : 0;
    partial_.clear();
    nearest_.clear();
    for (std::size_t q = 0; q < n; ++q) {
      const int b = bins_[q];
      if (b < front_limit) {
        out_id[front] = id[q], out_d2[front++] = d2[q];
      } else if (split && b == first_bin) {
        nearest_.emplace_back(d2[q], id[q]);
      } else if (b < kth_bin) {
        out_id[back] = id[q], out_d2[back++] = d2[q];
      } else if (b == kth_bin) {
        partial_.emplace_back(d2[q], id[q]);
      }
    }
    if (split) {
      std::nth_element(nearest_.begin(), nearest_.begin() + static_cast<std::ptrdiff_t>(first_ - front - 1), nearest_.end());
      for (const auto& [distance, near_id] : nearest_) out_id[front] = near_id, out_d2[front++] = distance;
    } else {
      back = front;
    }
    const std::size_t need = k_ - back;
    std::nth_element(partial_.begin(), partial_.begin() + static_cast<std::ptrdiff_t>(need - 1), partial_.end());
    for (std::size_t q = 0; q < need; ++q) out_id[back] = partial_[q].second, out_d2[back++] = partial_[q].first;
    if (first_ > 0 && !split) {
      // The first-th distance shares the k-th's bin (rare): order them here.
      nearest_.clear();
      for (std::size_t q = 0; q < k_; ++q) nearest_.emplace_back(out_d2[q], out_id[q]);
      std::nth_element(nearest_.begin(), nearest_.begin() + static_cast<std::ptrdiff_t>(first_ - 1), nearest_.end());
      for (std::size_t q = 0; q < k_; ++q) out_id[q] = nearest_[q].second, out_d2[q] = nearest_[q].first;
    }
  }

 private:
  std::size_t k_, first_;
  std::vector<std::uint8_t> bins_;
  std::vector<std::pair<float, std::uint32_t>> partial_, nearest_;
};

}  // namespace

void for_each_knn(const Points& points, std::size_t k, const KnnVisitor& visit, const std::vector<std::uint8_t>* only,
                  const TreeProvider& tree, float typical_kth, std::size_t nearest_first) {
  const std::size_t n = points.size();
  const auto wanted = [&](std::size_t i) { return only == nullptr || (*only)[i] != 0; };
  const std::size_t k_eff = n == 0 ? 0 : std::min(k, n - 1);
  const std::size_t first = nearest_first < k_eff ? nearest_first : 0;  // 0: no order needed
  if (k_eff == 0) {
    for (std::size_t i = 0; i < n; ++i) {
      if (wanted(i)) visit(static_cast<std::uint32_t>(i), {}, {});
    }
    return;
  }
  // Either block covers at least 1.4 times the typical k-th distance, so only sparse points
  // (edges, outliers) grow it or fall back to the k-d tree.
  const BlockShape shape = k_eff >= kFineFrom ? kFine : kCoarse;
  float cell = shape.cell_factor * (typical_kth > 0.0f ? typical_kth : typical_kth_distance(points, k_eff));
  if (!(cell > 1e-6f)) cell = 1e-3f;  // duplicates everywhere: any cell works, the check below stays exact
  const Grid grid = build_grid(points, cell);
  const float near_radius = kNearReach * cell / shape.cell_factor;

  // Points the grid cannot settle (sparse outliers), for the k-d tree after the grid pass.
  std::mutex pending_mutex;
  std::vector<std::uint32_t> tree_pending;  // positions in grid order

  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, grid.cells.size(), 8), [&](const tbb::blocked_range<std::size_t>& range) {
    std::vector<float> cx, cy, cz, d2, inside_d2;
    std::vector<std::uint32_t> cid, inside_id, pending, neighbours(k_eff + 1);
    std::vector<float> neighbour_d2(k_eff + 1);
    NearestSelector selector(k_eff, first);
    for (std::size_t c = range.begin(); c != range.end(); ++c) {
      bool any = false;
      for (std::uint32_t j = grid.begin[c]; j < grid.begin[c + 1]; ++j) any = any || wanted(grid.order[j]);
      if (!any) continue;
      cx.clear(), cy.clear(), cz.clear(), cid.clear();
      std::size_t self_offset = 0;  // where this cell's own points start among the candidates
      const Eigen::Vector3i& home = grid.cells[c];
      // Appends the candidates of the cells at Chebyshev distance `from`..`to` from home.
      const auto add_cells = [&](int from, int to) {
        for (int dx = -to; dx <= to; ++dx) {
          for (int dy = -to; dy <= to; ++dy) {
            for (int dz = -to; dz <= to; ++dz) {
              if (std::max({std::abs(dx), std::abs(dy), std::abs(dz)}) < from) continue;
              const std::uint32_t other = grid.index.find(pack_voxel(home + Eigen::Vector3i(dx, dy, dz)));
              if (other == VoxelIndex::kNone) continue;
              if (other == c) self_offset = cid.size();
              for (std::uint32_t j = grid.begin[other]; j < grid.begin[other + 1]; ++j) {
                cx.push_back(grid.xs[j]), cy.push_back(grid.ys[j]), cz.push_back(grid.zs[j]);
                cid.push_back(grid.order[j]);
              }
            }
          }
        }
      };
      // Finds point j's k nearest among the candidates of the block `reach` cells around
      // home and visits it; false when its k-th neighbour may lie outside the block.
      const auto solve = [&](std::uint32_t j, int reach) {
        const std::size_t m = cid.size();
        d2.resize(m);
        inside_d2.resize(m + 1);
        inside_id.resize(m + 1);
        const float px = grid.xs[j], py = grid.ys[j], pz = grid.zs[j];
        for (std::size_t q = 0; q < m; ++q) {
          const float ex = cx[q] - px, ey = cy[q] - py, ez = cz[q] - pz;
          d2[q] = ex * ex + ey * ey + ez * ez;
        }
        // Every point outside the block is at least `coverage` away from this point.
        const Eigen::Vector3f p(px, py, pz);
        const Eigen::Vector3f low = (home.array() - reach).cast<float>() * grid.cell_size;
        const Eigen::Vector3f high = (home.array() + reach + 1).cast<float>() * grid.cell_size;
        const float coverage = std::min((p - low).minCoeff(), (high - p).minCoeff());
        d2[self_offset + (j - grid.begin[c])] = std::numeric_limits<float>::infinity();
        // The candidates within a radius, compacted without branches.
        const auto gather_within = [&](float radius) {
          const float limit = radius * radius;
          std::size_t inside = 0;
          for (std::size_t q = 0; q < m; ++q) {
            inside_d2[inside] = d2[q], inside_id[inside] = cid[q];
            inside += d2[q] < limit ? 1 : 0;
          }
          return inside;
        };
        // Every point within the radius is a candidate, so the k nearest among those inside
        // it are exact once there are k. Most k-th distances lie near the typical one: the
        // near radius holds about half of the coverage sphere's candidates.
        float radius = std::min(coverage, near_radius);
        std::size_t inside = gather_within(radius);
        if (inside < k_eff && radius < coverage) inside = gather_within(radius = coverage);
        if (inside < k_eff) return false;
        selector.select(inside_d2.data(), inside_id.data(), inside, radius * radius, neighbours.data(), neighbour_d2.data());
        visit(grid.order[j], std::span<const std::uint32_t>(neighbours.data(), k_eff),
              std::span<const float>(neighbour_d2.data(), k_eff));
        return true;
      };
      add_cells(0, shape.reach);
      pending.clear();
      for (std::uint32_t j = grid.begin[c]; j < grid.begin[c + 1]; ++j) {
        if (wanted(grid.order[j]) && !solve(j, shape.reach)) pending.push_back(j);
      }
      // Points near the cloud's edges reach further: the cell's block grows ring by ring
      // for them (still one candidate list for the cell) before the k-d tree takes over.
      for (int reach = shape.reach + 1; reach <= shape.max_reach && !pending.empty(); ++reach) {
        add_cells(reach, reach);
        std::erase_if(pending, [&](std::uint32_t j) { return solve(j, reach); });
      }
      if (!pending.empty()) {
        std::lock_guard lock(pending_mutex);
        tree_pending.insert(tree_pending.end(), pending.begin(), pending.end());
      }
    }
  });
  if (tree_pending.empty()) return;
  std::unique_ptr<KdTree> own_tree;
  const KdTree& kd = tree ? tree() : *(own_tree = std::make_unique<KdTree>(points));
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, tree_pending.size(), 16), [&](const tbb::blocked_range<std::size_t>& range) {
    std::vector<std::uint32_t> neighbours(k_eff + 1);
    std::vector<float> neighbour_d2(k_eff + 1);
    for (std::size_t t = range.begin(); t != range.end(); ++t) {
      // The tree's neighbours come sorted by distance: nearest_first holds as well.
      const std::uint32_t j = tree_pending[t], id = grid.order[j];
      const Eigen::Vector3f p(grid.xs[j], grid.ys[j], grid.zs[j]);
      const std::size_t found = kd.knn(p, k_eff + 1, neighbours.data(), neighbour_d2.data());
      std::size_t count = 0;
      for (std::size_t q = 0; q < found && count < k_eff; ++q) {
        if (neighbours[q] != id) neighbours[count] = neighbours[q], neighbour_d2[count++] = neighbour_d2[q];
      }
      visit(id, std::span<const std::uint32_t>(neighbours.data(), count), std::span<const float>(neighbour_d2.data(), count));
    }
  });
}

}  // namespace orslam::recon
