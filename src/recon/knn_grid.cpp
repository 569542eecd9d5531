#include "recon/knn_grid.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <mutex>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "recon/point_grid.h"

namespace orslam::recon {
namespace {

// Cells searched on each side of a point's cell, first and at most (for points near
// edges, before the coarse pass), and the cell in typical k-th distances: both blocks cover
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
// Points whose k-th neighbour lies beyond the largest block (fragments apart from the
// surfaces: 400-700 of a camera map's 20-50k voxels) are searched again on a grid this
// many times coarser; the few beyond its blocks too (under 150) visit its cells in order.
constexpr float kCoarsening = 4.0f;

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

// Selects the k nearest of n candidates whose squared distances all lie in [0, limit),
// by a histogram of d2: the bin holding the k-th distance is found by counting, only its
// few entries are sorted. Much cheaper than nth_element over all candidates. With
// first > 0 the first `first` results are the nearest ones (unordered among themselves).
class NearestSelector {
 public:
  NearestSelector(std::size_t k, std::size_t first) : k_(k), first_(first) {}

  // Writes k ids and squared distances to out_id, out_d2 (n >= k).
  void select(const float* d2, const std::uint32_t* id, std::size_t n, float limit, std::uint32_t* out_id, float* out_d2) {
    const Bins bins = count_bins(d2, n, limit);
    const int kth_bin = bins.kth, first_bin = bins.first;
    // Three groups in place: bins before first_bin (all among the first), first_bin's
    // (partially sorted: its nearest complete them, the rest follow), then the bins up
    // to the k-th's (whose bin is partially sorted as well).
    const bool split = first_bin >= 0 && first_bin < kth_bin;
    const int front_limit = split ? first_bin : kth_bin;
    std::size_t front = 0, back = split ? bins.below_first + bins.histogram[static_cast<std::size_t>(first_bin)] : 0;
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

  // The same selection reduced to what the k = 100 users need (KnnSummary): no list of
  // k ids is built. The distances below the k-th's bin are summed in one branch-free
  // pass, and one more pass picks out the few candidates still to be sorted.
  KnnSummary summarize(const float* d2, const std::uint32_t* id, std::size_t n, float limit) {
    const Bins bins = count_bins(d2, n, limit);
    // d2 * scale < kth_bin is exactly "in a bin before the k-th's" (bins truncate d2 * scale).
    const float scale = bins.scale, edge = static_cast<float>(bins.kth);
    constexpr std::size_t kLanes = 8;  // independent sums, so the compiler vectorizes the loop
    std::array<float, kLanes> lanes{};
    std::size_t q = 0;
    for (; q + kLanes <= n; q += kLanes) {
      for (std::size_t l = 0; l < kLanes; ++l) lanes[l] += d2[q + l] * scale < edge ? std::sqrt(d2[q + l]) : 0.0f;
    }
    for (; q < n; ++q) lanes[0] += d2[q] * scale < edge ? std::sqrt(d2[q]) : 0.0f;
    double sum = 0.0;
    for (float lane : lanes) sum += lane;

    // Without branches: the ids before the first-th's bin, the entries of its bin (when it
    // lies before the k-th's) and of the k-th's bin.
    const bool split = bins.first >= 0 && bins.first < bins.kth;
    const int first_bin = split ? bins.first : bins.kth;  // the nearest come from bins before it, then from it
    nearest_ids_.resize(n + 1);
    nearest_.resize(n + 1);
    partial_.resize(n + 1);
    std::size_t near_count = 0, first_count = 0, kth_count = 0;
    for (q = 0; q < n; ++q) {
      const int b = bins_[q];
      nearest_ids_[near_count] = id[q];
      near_count += b < first_bin ? 1 : 0;
      nearest_[first_count] = {d2[q], id[q]};
      first_count += split && b == first_bin ? 1 : 0;
      partial_[kth_count] = {d2[q], id[q]};
      kth_count += b == bins.kth ? 1 : 0;
    }
    const std::size_t need = k_ - bins.below;  // >= 1: the k-th's bin holds the k-th
    const auto kth_entries = partial_.begin();
    std::nth_element(kth_entries, kth_entries + static_cast<std::ptrdiff_t>(need - 1), kth_entries + static_cast<std::ptrdiff_t>(kth_count));
    const float farthest = partial_[need - 1].first;
    for (std::size_t e = 0; e < need; ++e) sum += std::sqrt(partial_[e].first);
    if (first_ > 0) {
      // The nearest still missing come from first_bin: its own entries, or the k-th's chosen ones.
      const auto from = split ? nearest_.begin() : kth_entries;
      const std::size_t available = split ? first_count : need, take = first_ - near_count;
      std::nth_element(from, from + static_cast<std::ptrdiff_t>(take - 1), from + static_cast<std::ptrdiff_t>(available));
      for (std::size_t e = 0; e < take; ++e) nearest_ids_[near_count++] = from[static_cast<std::ptrdiff_t>(e)].second;
    }
    return {.count = k_, .distance_sum = sum, .farthest_squared = farthest,
            .nearest = std::span<const std::uint32_t>(nearest_ids_.data(), first_)};
  }

 private:
  struct Bins {
    float scale = 0.0f;  // bin of a candidate: d2 * scale, truncated
    std::array<std::uint32_t, kBins> histogram{};
    int kth = kBins - 1, first = -1;  // the bins of the k-th and the first-th distance (-1: first = 0)
    std::size_t below = 0, below_first = 0;  // candidates in the bins before them
  };

  // Fills bins_ (one bin per candidate) and finds the bins of the k-th and first-th distance.
  Bins count_bins(const float* d2, std::size_t n, float limit) {
    Bins bins;
    bins.scale = static_cast<float>(kBins) / limit;
    bins_.resize(n);
    for (std::size_t q = 0; q < n; ++q) {
      const int b = std::min(kBins - 1, static_cast<int>(d2[q] * bins.scale));
      bins_[q] = static_cast<std::uint8_t>(b);
      ++bins.histogram[static_cast<std::size_t>(b)];
    }
    std::size_t below = 0;
    for (int b = 0; b < kBins; ++b) {
      const std::size_t here = bins.histogram[static_cast<std::size_t>(b)];
      if (bins.first < 0 && first_ > 0 && below + here >= first_) bins.first = b, bins.below_first = below;
      if (below + here >= k_) {
        bins.kth = b;
        break;
      }
      below += here;
    }
    bins.below = below;
    return bins;
  }

  std::size_t k_, first_;
  std::vector<std::uint8_t> bins_;
  std::vector<std::uint32_t> nearest_ids_;
  std::vector<std::pair<float, std::uint32_t>> partial_, nearest_;
};

// One cell's points: a run of positions in grid order.
struct Run {
  std::uint32_t begin, end;
};

// The candidates of a cell's block in coordinate arrays, with where the cell's own points
// (the run starting at home_begin) start among them.
struct Candidates {
  std::vector<float> x, y, z;
  std::vector<std::uint32_t> id;
  std::size_t self = 0;

  void clear() { x.clear(), y.clear(), z.clear(), id.clear(), self = 0; }
  // Appends every point of the runs.
  void append(const PointGrid& grid, std::span<const Run> runs, std::uint32_t home_begin) {
    for (const Run& run : runs) {
      if (run.begin == home_begin) self = id.size();
      x.insert(x.end(), grid.xs.begin() + run.begin, grid.xs.begin() + run.end);
      y.insert(y.end(), grid.ys.begin() + run.begin, grid.ys.begin() + run.end);
      z.insert(z.end(), grid.zs.begin() + run.begin, grid.zs.begin() + run.end);
      id.insert(id.end(), grid.order.begin() + run.begin, grid.order.begin() + run.end);
    }
  }
  // Replaces the candidates by the points of the runs within `radius` of the box [low,
  // high], in order (compacted without branches). The box's own points lie in it.
  void assign_within_of_box(const PointGrid& grid, std::span<const Run> runs, std::uint32_t home_begin, const Eigen::Vector3f& low,
                            const Eigen::Vector3f& high, float radius) {
    std::size_t total = 0;
    for (const Run& run : runs) total += run.end - run.begin;
    x.resize(total), y.resize(total), z.resize(total), id.resize(total);
    const float limit = radius * radius;
    std::size_t kept = 0;
    for (const Run& run : runs) {
      if (run.begin == home_begin) self = kept;
      for (std::uint32_t j = run.begin; j < run.end; ++j) {
        const float px = grid.xs[j], py = grid.ys[j], pz = grid.zs[j];
        const float ex = std::max(0.0f, std::max(low.x() - px, px - high.x()));
        const float ey = std::max(0.0f, std::max(low.y() - py, py - high.y()));
        const float ez = std::max(0.0f, std::max(low.z() - pz, pz - high.z()));
        x[kept] = px, y[kept] = py, z[kept] = pz, id[kept] = grid.order[j];
        kept += ex * ex + ey * ey + ez * ez < limit ? 1 : 0;
      }
    }
    x.resize(kept), y.resize(kept), z.resize(kept), id.resize(kept);
  }
};

// Exact k nearest neighbours of one point by visiting the grid's cells in order of the
// distance from the point to their boxes, until the next box lies beyond the k-th found:
// for the few points far from the rest, on a grid of a few hundred cells.
class ByCellDistance {
 public:
  ByCellDistance(const PointGrid& grid, std::size_t k) : grid_(grid), k_(k) {}

  // Point j (a position in grid order): its neighbours, nearest first, in ids() and squared_distances().
  void search(std::uint32_t j) {
    const Eigen::Vector3f p(grid_.xs[j], grid_.ys[j], grid_.zs[j]);
    const float size = grid_.cell_size, pad = PointGrid::kBorderPad * size;
    cells_.clear();
    for (std::uint32_t c = 0; c < grid_.cells.size(); ++c) {
      const Eigen::Vector3f low = grid_.cells[c].cast<float>() * size - Eigen::Vector3f::Constant(pad);
      const Eigen::Vector3f high = low + Eigen::Vector3f::Constant(size + 2.0f * pad);
      const Eigen::Vector3f outside = (low - p).cwiseMax(p - high).cwiseMax(0.0f);
      cells_.emplace_back(outside.squaredNorm(), c);
    }
    // A min-heap of the cells by their boxes' squared distance: only the nearest few are popped.
    std::make_heap(cells_.begin(), cells_.end(), std::greater<>());
    nearest_.clear();  // a max-heap of the k nearest so far
    for (auto end = cells_.end(); end != cells_.begin(); --end) {
      const auto [bound, c] = cells_.front();
      if (nearest_.size() == k_ && bound >= nearest_.front().first) break;
      std::pop_heap(cells_.begin(), end, std::greater<>());
      for (std::uint32_t q = grid_.begin[c]; q < grid_.begin[c + 1]; ++q) {
        if (q == j) continue;
        const float ex = grid_.xs[q] - p.x(), ey = grid_.ys[q] - p.y(), ez = grid_.zs[q] - p.z();
        const float d2 = ex * ex + ey * ey + ez * ez;
        if (nearest_.size() < k_) {
          nearest_.emplace_back(d2, grid_.order[q]);
          std::push_heap(nearest_.begin(), nearest_.end());
        } else if (d2 < nearest_.front().first) {
          std::pop_heap(nearest_.begin(), nearest_.end());
          nearest_.back() = {d2, grid_.order[q]};
          std::push_heap(nearest_.begin(), nearest_.end());
        }
      }
    }
    std::sort_heap(nearest_.begin(), nearest_.end());
    ids_.clear(), d2_.clear();
    for (const auto& [d2, id] : nearest_) d2_.push_back(d2), ids_.push_back(id);
  }
  std::span<const std::uint32_t> ids() const { return ids_; }
  std::span<const float> squared_distances() const { return d2_; }

 private:
  const PointGrid& grid_;
  std::size_t k_;
  std::vector<std::pair<float, std::uint32_t>> cells_, nearest_;
  std::vector<std::uint32_t> ids_;
  std::vector<float> d2_;
};

// The grid search behind both entry points. make_output(k_eff, first) makes what a
// worker thread does with a point's neighbours, an object with
//   from_candidates(point, d2, ids, n, limit): n >= k candidates, all d2 < limit, every
//     point nearer than sqrt(limit) among them;
//   from_sorted(point, ids, d2): the k neighbours of a sparse point, nearest first;
//   none(point): a point with no neighbours (a cloud of one).
// coarse: the pass over the sparse points of a finer one.
template <class MakeOutput>
void search(const Points& points, std::size_t k, std::size_t nearest_first, const std::vector<std::uint8_t>* only,
            float typical_kth, const MakeOutput& make_output, bool coarse = false) {
  const std::size_t n = points.size();
  const auto wanted = [&](std::size_t i) { return only == nullptr || (*only)[i] != 0; };
  const std::size_t k_eff = n == 0 ? 0 : std::min(k, n - 1);
  const std::size_t first = std::min(nearest_first, k_eff);
  if (k_eff == 0) {
    auto output = make_output(0, 0);
    for (std::size_t i = 0; i < n; ++i) {
      if (wanted(i)) output.none(static_cast<std::uint32_t>(i));
    }
    return;
  }
  // Either block covers at least 1.4 times the typical k-th distance, so only sparse points
  // (edges, outliers) grow it or go to the coarse pass.
  const BlockShape shape = k_eff >= kFineFrom ? kFine : kCoarse;
  float cell = shape.cell_factor * (typical_kth > 0.0f ? typical_kth : typical_kth_distance(points, k_eff));
  if (!(cell > 1e-6f)) cell = 1e-3f;  // duplicates everywhere: any cell works, the check below stays exact
  const PointGrid grid(points, cell);
  const float near_radius = kNearReach * cell / shape.cell_factor;

  // Points the blocks cannot settle (sparse outliers), for the coarse pass after this one.
  std::mutex sparse_mutex;
  std::vector<std::uint32_t> sparse;  // positions in grid order

  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, grid.cells.size(), 8), [&](const tbb::blocked_range<std::size_t>& range) {
    Candidates block, near;
    std::vector<Run> runs;
    std::vector<float> d2, inside_d2;
    std::vector<std::uint32_t> inside_id, pending;
    auto output = make_output(k_eff, first);
    for (std::size_t c = range.begin(); c != range.end(); ++c) {
      bool any = false;
      for (std::uint32_t j = grid.begin[c]; j < grid.begin[c + 1]; ++j) any = any || wanted(grid.order[j]);
      if (!any) continue;
      runs.clear();
      const Eigen::Vector3i& home = grid.cells[c];
      // Appends the runs of the cells at Chebyshev distance `from`..`to` from home.
      const auto add_cells = [&](int from, int to) {
        for (int dx = -to; dx <= to; ++dx) {
          for (int dy = -to; dy <= to; ++dy) {
            for (int dz = -to; dz <= to; ++dz) {
              if (std::max({std::abs(dx), std::abs(dy), std::abs(dz)}) < from) continue;
              const std::uint32_t other = grid.index.find(pack_voxel(home + Eigen::Vector3i(dx, dy, dz)));
              if (other != VoxelIndex::kNone) runs.push_back({grid.begin[other], grid.begin[other + 1]});
            }
          }
        }
      };
      // The whole block's candidates, copied only for the points that need them.
      bool block_copied = false;
      const auto whole_block = [&]() -> const Candidates& {
        if (!block_copied) block.clear(), block.append(grid, runs, grid.begin[c]), block_copied = true;
        return block;
      };
      // Point j's k nearest among the candidates within `radius` of it, when there are k;
      // false otherwise. Exact when every point within the radius is a candidate.
      const auto solve_within = [&](const Candidates& candidates, std::uint32_t j, float radius) {
        const std::size_t m = candidates.id.size();
        d2.resize(m);
        inside_d2.resize(m + 1);
        inside_id.resize(m + 1);
        const float px = grid.xs[j], py = grid.ys[j], pz = grid.zs[j];
        for (std::size_t q = 0; q < m; ++q) {
          const float ex = candidates.x[q] - px, ey = candidates.y[q] - py, ez = candidates.z[q] - pz;
          d2[q] = ex * ex + ey * ey + ez * ez;
        }
        d2[candidates.self + (j - grid.begin[c])] = std::numeric_limits<float>::infinity();
        // The candidates within the radius, compacted without branches.
        const float limit = radius * radius;
        std::size_t inside = 0;
        for (std::size_t q = 0; q < m; ++q) {
          inside_d2[inside] = d2[q], inside_id[inside] = candidates.id[q];
          inside += d2[q] < limit ? 1 : 0;
        }
        if (inside < k_eff) return false;
        output.from_candidates(grid.order[j], inside_d2.data(), inside_id.data(), inside, limit);
        return true;
      };
      // Every point outside the block `reach` cells around home is at least this far from j.
      const auto coverage = [&](std::uint32_t j, int reach) {
        const Eigen::Vector3f p(grid.xs[j], grid.ys[j], grid.zs[j]);
        const Eigen::Vector3f low = (home.array() - reach).cast<float>() * grid.cell_size;
        const Eigen::Vector3f high = (home.array() + reach + 1).cast<float>() * grid.cell_size;
        return std::min((p - low).minCoeff(), (high - p).minCoeff());
      };
      add_cells(0, shape.reach);
      // Most k-th distances lie near the typical one, so each point first looks within the
      // near radius (inside the block's coverage), among the candidates that lie within it
      // of the home cell: about 70% of the block's on a surface.
      // (The box is padded by a thousandth of a cell: a point on the cell's border may lie a
      // rounding error outside it.)
      const Eigen::Vector3f cell_low = home.cast<float>() * grid.cell_size;
      const Eigen::Vector3f pad = Eigen::Vector3f::Constant(PointGrid::kBorderPad * grid.cell_size);
      near.assign_within_of_box(grid, runs, grid.begin[c], cell_low - pad, cell_low + Eigen::Vector3f::Constant(grid.cell_size) + pad,
                                near_radius);
      pending.clear();
      for (std::uint32_t j = grid.begin[c]; j < grid.begin[c + 1]; ++j) {
        if (!wanted(grid.order[j])) continue;
        const float covered = coverage(j, shape.reach);
        const bool solved = (near_radius < covered && solve_within(near, j, near_radius)) || solve_within(whole_block(), j, covered);
        if (!solved) pending.push_back(j);
      }
      // Points near the cloud's edges reach further: the cell's block grows ring by ring
      // for them (still one candidate list for the cell) before the coarse pass takes over.
      for (int reach = shape.reach + 1; reach <= shape.max_reach && !pending.empty(); ++reach) {
        whole_block();
        const std::size_t old_runs = runs.size();
        add_cells(reach, reach);
        block.append(grid, std::span<const Run>(runs).subspan(old_runs), grid.begin[c]);
        std::erase_if(pending, [&](std::uint32_t j) { return solve_within(block, j, coverage(j, reach)); });
      }
      if (!pending.empty()) {
        std::lock_guard lock(sparse_mutex);
        sparse.insert(sparse.end(), pending.begin(), pending.end());
      }
    }
  });
  if (sparse.empty()) return;
  if (!coarse) {
    // The sparse points again, on a grid kCoarsening times coarser (its build: a tenth of
    // a k-d tree's over the cloud, which took 5-8 ms per camera keyframe); the few beyond
    // its blocks visit its cells in order of distance.
    std::vector<std::uint8_t> sparse_flags(n, 0);
    for (std::uint32_t j : sparse) sparse_flags[grid.order[j]] = 1;
    search(points, k, nearest_first, &sparse_flags, kCoarsening * cell / shape.cell_factor, make_output, true);
    return;
  }
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, sparse.size(), 4), [&](const tbb::blocked_range<std::size_t>& range) {
    auto output = make_output(k_eff, first);
    ByCellDistance nearest(grid, k_eff);
    for (std::size_t t = range.begin(); t != range.end(); ++t) {
      const std::uint32_t j = sparse[t];
      nearest.search(j);
      output.from_sorted(grid.order[j], nearest.ids(), nearest.squared_distances());
    }
  });
}

// Full lists: the visitor gets the k ids and squared distances.
class ListOutput {
 public:
  ListOutput(const KnnVisitor& visit, std::size_t k, std::size_t first)
      : visit_(visit), k_(k), selector_(k, first < k ? first : 0), ids_(k + 1), d2_(k + 1) {}  // all k: no order needed
  void from_candidates(std::uint32_t point, const float* d2, const std::uint32_t* ids, std::size_t n, float limit) {
    selector_.select(d2, ids, n, limit, ids_.data(), d2_.data());
    visit_(point, std::span<const std::uint32_t>(ids_.data(), k_), std::span<const float>(d2_.data(), k_));
  }
  // A sparse point's neighbours come sorted by distance: nearest_first holds as well.
  void from_sorted(std::uint32_t point, std::span<const std::uint32_t> ids, std::span<const float> d2) { visit_(point, ids, d2); }
  void none(std::uint32_t point) { visit_(point, {}, {}); }

 private:
  const KnnVisitor& visit_;
  std::size_t k_;
  NearestSelector selector_;
  std::vector<std::uint32_t> ids_;
  std::vector<float> d2_;
};

class SummaryOutput {
 public:
  SummaryOutput(const KnnSummaryVisitor& visit, std::size_t k, std::size_t first) : visit_(visit), first_(first), selector_(k, first) {}
  void from_candidates(std::uint32_t point, const float* d2, const std::uint32_t* ids, std::size_t n, float limit) {
    visit_(point, selector_.summarize(d2, ids, n, limit));
  }
  void from_sorted(std::uint32_t point, std::span<const std::uint32_t> ids, std::span<const float> d2) {
    KnnSummary summary{.count = ids.size(), .farthest_squared = d2.empty() ? 0.0f : d2.back(),
                       .nearest = ids.first(std::min(first_, ids.size()))};
    for (float v : d2) summary.distance_sum += std::sqrt(v);
    visit_(point, summary);
  }
  void none(std::uint32_t point) { visit_(point, KnnSummary{}); }

 private:
  const KnnSummaryVisitor& visit_;
  std::size_t first_;
  NearestSelector selector_;
};

}  // namespace

void for_each_knn(const Points& points, std::size_t k, const KnnVisitor& visit, const std::vector<std::uint8_t>* only,
                  float typical_kth, std::size_t nearest_first) {
  search(points, k, nearest_first, only, typical_kth,
                     [&](std::size_t k_eff, std::size_t first) { return ListOutput(visit, k_eff, first); });
}

void for_each_knn_summary(const Points& points, std::size_t k, std::size_t nearest_first, const KnnSummaryVisitor& visit,
                          const std::vector<std::uint8_t>* only, float typical_kth) {
  search(points, k, nearest_first, only, typical_kth,
                        [&](std::size_t k_eff, std::size_t first) { return SummaryOutput(visit, k_eff, first); });
}

}  // namespace orslam::recon
