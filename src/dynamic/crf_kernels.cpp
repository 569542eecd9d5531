#include "dynamic/crf_kernels.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>

namespace orslam::dynamic::detail {

double max_kernel_alpha(const CrfOptions& options) {
  return options.mu_alpha + options.cue_kernel_saturation * options.sigma_alpha;
}

int max_kernel_beta(const CrfOptions& options) {
  return static_cast<int>(std::ceil(options.mu_beta + options.cue_kernel_saturation * options.sigma_beta));
}

std::vector<KernelFeatures> kernel_features(std::span<const LandmarkCues> cues, const CrfOptions& options) {
  const double max_alpha = max_kernel_alpha(options);
  const int max_beta = max_kernel_beta(options);
  std::vector<KernelFeatures> features(cues.size());
  for (std::size_t i = 0; i < cues.size(); ++i) {
    features[i].pixel = cues[i].pixel;
    features[i].alpha = std::clamp(cues[i].alpha, 0.0, max_alpha);
    features[i].beta = std::clamp(cues[i].beta, 0, max_beta);
  }
  return features;
}

void PositionKernel::rebuild(std::span<const KernelFeatures> features, double sigma_px) {
  size_ = features.size();
  edges_.clear();
  if (features.empty()) return;
  const double cutoff = kPositionCutoffSigmas * sigma_px;
  const double cell = cutoff / 2.0;  // neighbours lie within +-2 cells
  double min_x = features[0].pixel.x(), min_y = features[0].pixel.y();
  for (const KernelFeatures& f : features) {
    min_x = std::min(min_x, f.pixel.x());
    min_y = std::min(min_y, f.pixel.y());
  }
  // Landmarks sorted by cell key (row << 32 | column): the cells of one row form a contiguous
  // key range. Pixels are copied in that order so the neighbour scans read contiguous memory.
  std::vector<Item>& items = items_;
  items.resize(features.size());
  for (std::size_t i = 0; i < features.size(); ++i) {
    const auto row = static_cast<std::int64_t>((features[i].pixel.y() - min_y) / cell);
    const auto col = static_cast<std::int64_t>((features[i].pixel.x() - min_x) / cell);
    items[i] = {(row << 32) + col, static_cast<int>(i)};
  }
  std::sort(items.begin(), items.end(), [](const Item& a, const Item& b) { return a.key < b.key; });
  std::vector<std::int64_t>& keys = keys_;
  std::vector<Eigen::Vector2d>& pixels = pixels_;
  keys.resize(items.size());
  pixels.resize(items.size());
  for (std::size_t k = 0; k < items.size(); ++k) {
    keys[k] = items[k].key;
    pixels[k] = features[static_cast<std::size_t>(items[k].index)].pixel;
  }
  edges_.reserve(features.size() * 48);  // about the neighbours within the cutoff at 1000 landmarks in 640x480
  const double cutoff2 = cutoff * cutoff;
  const double inv_two_sigma2 = 1.0 / (2.0 * sigma_px * sigma_px);
  auto add_range = [&](std::size_t k, std::size_t begin, std::size_t end) {
    for (std::size_t m = begin; m < end; ++m) {
      const double d2 = (pixels[k] - pixels[m]).squaredNorm();
      if (d2 < cutoff2) edges_.push_back({items[k].index, items[m].index, std::exp(-d2 * inv_two_sigma2)});
    }
  };
  // Each pair once: later landmarks of the same row of cells (the sort order), then the next two rows.
  for (std::size_t k = 0; k < items.size(); ++k) {
    const std::int64_t row = keys[k] >> 32, col = keys[k] & 0xffffffff;
    const auto row_end = static_cast<std::size_t>(
        std::upper_bound(keys.begin() + static_cast<std::ptrdiff_t>(k), keys.end(), (row << 32) + col + 2) - keys.begin());
    add_range(k, k + 1, row_end);
    for (std::int64_t r = row + 1; r <= row + 2; ++r) {
      const auto begin = std::lower_bound(keys.begin() + static_cast<std::ptrdiff_t>(row_end), keys.end(),
                                          (r << 32) + std::max<std::int64_t>(col - 2, 0));
      const auto end = std::upper_bound(begin, keys.end(), (r << 32) + col + 2);
      add_range(k, static_cast<std::size_t>(begin - keys.begin()), static_cast<std::size_t>(end - keys.begin()));
    }
  }
}

void PositionKernel::apply(std::span<const double> v, std::span<double> out) const {
  std::fill(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(size_), 0.0);
  for (const Edge& e : edges_) {
    const auto a = static_cast<std::size_t>(e.first), b = static_cast<std::size_t>(e.second);
    out[a] += e.weight * v[b];
    out[b] += e.weight * v[a];
  }
}

void CueKernel::rebuild(std::span<const KernelFeatures> features, double max_alpha, int max_beta,
                        double sigma_alpha, double sigma_beta) {
  cell_.clear();
  offset_.clear();
  target_.clear();
  g0_.clear();
  g1_.clear();
  g2_.clear();
  beta_weight_.clear();
  const double bin_width = 1.0 / kBinsPerSigma;  // in sigmas of alpha
  bins_ = static_cast<int>(std::ceil(max_alpha / sigma_alpha / bin_width)) + 1;
  rows_ = max_beta + 1;
  radius_ = static_cast<int>(std::ceil(kCutoffSigmas * kBinsPerSigma));
  beta_radius_ = static_cast<int>(std::ceil(kCutoffSigmas * sigma_beta));
  for (int m = -radius_; m <= radius_; ++m) {
    const double d = m * bin_width;
    const double g = std::exp(-0.5 * d * d);
    g0_.push_back(g);
    g1_.push_back(-d * g);
    g2_.push_back(0.5 * (d * d - 1.0) * g);
  }
  for (int d = -beta_radius_; d <= beta_radius_; ++d) {
    beta_weight_.push_back(std::exp(-0.5 * d * d / (sigma_beta * sigma_beta)));
  }
  bin_lo_ = bins_;
  bin_hi_ = -1;
  row_lo_ = rows_;
  row_hi_ = -1;
  for (const KernelFeatures& f : features) {
    const double x = f.alpha / sigma_alpha;
    const int bin = std::clamp(static_cast<int>(std::lround(x / bin_width)), 0, bins_ - 1);
    cell_.push_back(f.beta * bins_ + bin);
    offset_.push_back(x - bin * bin_width);
    bin_lo_ = std::min(bin_lo_, bin);
    bin_hi_ = std::max(bin_hi_, bin);
    row_lo_ = std::min(row_lo_, f.beta);
    row_hi_ = std::max(row_hi_, f.beta);
  }
  // The occupied cells, where the alpha convolution is evaluated.
  target_cell_.assign(cell_.begin(), cell_.end());
  std::sort(target_cell_.begin(), target_cell_.end());
  target_cell_.erase(std::unique(target_cell_.begin(), target_cell_.end()), target_cell_.end());
  for (int c : cell_) {
    target_.push_back(static_cast<int>(std::lower_bound(target_cell_.begin(), target_cell_.end(), c) -
                                       target_cell_.begin()));
  }
  const auto cells = static_cast<std::size_t>(bins_ * rows_);
  for (auto* grid : {&s0_, &s1_, &s2_, &t0_, &t1_, &t2_}) grid->assign(cells, 0.0);
  for (auto* values : {&u0_, &u1_, &u2_}) values->assign(target_cell_.size(), 0.0);
}

void CueKernel::apply(std::span<const double> v, std::span<double> out) const {
  if (cell_.empty()) return;
  // Splat: moments of the offsets per cell (occupied rectangle only).
  for (int row = row_lo_; row <= row_hi_; ++row) {
    const auto begin = static_cast<std::ptrdiff_t>(row * bins_ + bin_lo_), end = begin + (bin_hi_ - bin_lo_ + 1);
    for (auto* grid : {&s0_, &s1_, &s2_}) std::fill(grid->begin() + begin, grid->begin() + end, 0.0);
  }
  for (std::size_t i = 0; i < cell_.size(); ++i) {
    const auto c = static_cast<std::size_t>(cell_[i]);
    s0_[c] += v[i];
    s1_[c] += v[i] * offset_[i];
    s2_[c] += v[i] * offset_[i] * offset_[i];
  }
  // Along beta first (the kernel is separable, the two convolutions commute): exact Gaussian on
  // integer counts, over the occupied rectangle.
  for (int row = row_lo_; row <= row_hi_; ++row) {
    const std::size_t base = static_cast<std::size_t>(row * bins_);
    for (int bin = bin_lo_; bin <= bin_hi_; ++bin) {
      t0_[base + static_cast<std::size_t>(bin)] = 0.0;
      t1_[base + static_cast<std::size_t>(bin)] = 0.0;
      t2_[base + static_cast<std::size_t>(bin)] = 0.0;
    }
    const int from = std::max(row_lo_, row - beta_radius_), to = std::min(row_hi_, row + beta_radius_);
    for (int source = from; source <= to; ++source) {
      const double w = beta_weight_[static_cast<std::size_t>(row - source + beta_radius_)];
      const std::size_t source_base = static_cast<std::size_t>(source * bins_);
      for (int bin = bin_lo_; bin <= bin_hi_; ++bin) {
        const auto b = static_cast<std::size_t>(bin);
        t0_[base + b] += w * s0_[source_base + b];
        t1_[base + b] += w * s1_[source_base + b];
        t2_[base + b] += w * s2_[source_base + b];
      }
    }
  }
  // Along alpha, only at the occupied cells: with u = e_i - d_j (target and source offsets) and D
  // the bin-centre distance,
  //   sum_j v_j g(D + u) ~ sum_j v_j [g(D) + g'(D) u + g''(D) u^2 / 2] = A0 + e_i A1 + e_i^2 A2,
  //   A0 = g S0 - g' S1 + g''/2 S2,  A1 = g' S0 - g'' S1,  A2 = g''/2 S0.
  for (std::size_t t = 0; t < target_cell_.size(); ++t) {
    const int cell = target_cell_[t];
    const int row = cell / bins_, bin = cell % bins_;
    const std::size_t base = static_cast<std::size_t>(row * bins_);
    double a0 = 0.0, a1 = 0.0, a2 = 0.0;
    const int from = std::max(bin_lo_, bin - radius_), to = std::min(bin_hi_, bin + radius_);
    for (int source = from; source <= to; ++source) {
      const auto m = static_cast<std::size_t>(bin - source + radius_);
      const std::size_t c = base + static_cast<std::size_t>(source);
      a0 += g0_[m] * t0_[c] - g1_[m] * t1_[c] + g2_[m] * t2_[c];
      a1 += g1_[m] * t0_[c] - 2.0 * g2_[m] * t1_[c];
      a2 += g2_[m] * t0_[c];
    }
    u0_[t] = a0;
    u1_[t] = a1;
    u2_[t] = a2;
  }
  // Slice at each landmark's own offset, and leave out its own contribution (kernel value 1).
  for (std::size_t i = 0; i < cell_.size(); ++i) {
    const auto t = static_cast<std::size_t>(target_[i]);
    const double e = offset_[i];
    out[i] = u0_[t] + e * (u1_[t] + e * u2_[t]) - v[i];
  }
}

}  // namespace orslam::dynamic::detail
