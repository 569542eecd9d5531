#pragma once
// Pairwise kernels of the LC-CRF (lc_crf.cpp), as linear operators
// out_i = sum_{j != i} k(i, j) v_j over the landmarks of one frame.
// Dense mean-field over N landmarks costs O(N^2) kernel evaluations per iteration;
// these operators bring it to about O(N) with errors far below the figures that matter
// (tests compare them with the brute-force sums).
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "dynamic/dynamic_labelling.h"

namespace orslam::dynamic::detail {

// Kernel features of one landmark: image position and the clamped long-term cues.
struct KernelFeatures {
  Eigen::Vector2d pixel;
  double alpha = 0.0;  // clamped to the saturation (CrfOptions::cue_kernel_saturation)
  int beta = 0;        // clamped likewise, an integer observation count
};

std::vector<KernelFeatures> kernel_features(std::span<const LandmarkCues> cues, const CrfOptions& options);
double max_kernel_alpha(const CrfOptions& options);  // mu_alpha + saturation * sigma_alpha
int max_kernel_beta(const CrfOptions& options);      // ceil(mu_beta + saturation * sigma_beta)

// Position kernel exp(-|p_i - p_j|^2 / 2 sigma^2), truncated where it falls below
// exp(-kPositionCutoffSigmas^2 / 2) (3.7e-6): a uniform grid finds the neighbours once,
// the weights are kept as a symmetric sparse list.
class PositionKernel {
 public:
  static constexpr double kPositionCutoffSigmas = 5.0;

  PositionKernel() = default;
  PositionKernel(std::span<const KernelFeatures> features, double sigma_px) { rebuild(features, sigma_px); }
  // Replaces the landmarks, reusing the storage (no allocation per frame once warm).
  void rebuild(std::span<const KernelFeatures> features, double sigma_px);
  void apply(std::span<const double> v, std::span<double> out) const;  // out = K v (overwrites)
  std::size_t edge_count() const { return edges_.size(); }

 private:
  struct Edge {
    int first, second;  // first < second
    double weight;
  };
  struct Item {
    std::int64_t key;  // cell row << 32 | cell column
    int index;
  };
  std::size_t size_ = 0;
  std::vector<Edge> edges_;
  std::vector<Item> items_;  // scratch of rebuild()
  std::vector<std::int64_t> keys_;
  std::vector<Eigen::Vector2d> pixels_;
};

// Cue kernel exp(-(alpha_i - alpha_j)^2 / 2 sa^2 - (beta_i - beta_j)^2 / 2 sb^2).
// Beta is an integer, so the kernel is exact along beta on a grid with one row per count.
// Along alpha the landmarks are bucketed into bins of width sa / kBinsPerSigma; each bin keeps
// the zeroth to second moments of its landmarks' offsets from the bin centre, and the kernel is
// expanded to second order in the offsets (a Taylor expansion of the Gaussian about the distance
// between bin centres), so only grid convolutions remain: along beta over the occupied rectangle,
// along alpha at the occupied cells, O(N + cells * taps).
// The error is third order in the offsets: about 1e-4 of the kernel mass around a landmark.
class CueKernel {
 public:
  static constexpr int kBinsPerSigma = 8;
  static constexpr double kCutoffSigmas = 5.0;

  CueKernel() = default;
  CueKernel(std::span<const KernelFeatures> features, double max_alpha, int max_beta, double sigma_alpha,
            double sigma_beta) {
    rebuild(features, max_alpha, max_beta, sigma_alpha, sigma_beta);
  }
  // Replaces the landmarks, reusing the storage.
  void rebuild(std::span<const KernelFeatures> features, double max_alpha, int max_beta, double sigma_alpha,
               double sigma_beta);
  void apply(std::span<const double> v, std::span<double> out) const;  // out = K v (overwrites)

 private:
  int bins_ = 0, rows_ = 0;   // alpha bins, beta rows (0..max_beta)
  int bin_lo_ = 0, bin_hi_ = 0;  // occupied alpha bins [lo, hi]
  int row_lo_ = 0, row_hi_ = 0;  // occupied beta rows [lo, hi]
  std::vector<int> cell_;        // per landmark: row * bins_ + bin
  std::vector<int> target_cell_;  // the occupied cells, sorted
  std::vector<int> target_;       // per landmark: index into target_cell_
  std::vector<double> offset_;   // per landmark: alpha offset from its bin centre, in sigmas
  std::vector<double> g0_, g1_, g2_;  // g(D), g'(D), g''(D)/2 at D = m / kBinsPerSigma, m = -radius..radius
  std::vector<double> beta_weight_;   // exp(-d^2 / 2 sb^2), d = -beta_radius..beta_radius
  int radius_ = 0, beta_radius_ = 0;
  // Scratch reused by apply(): moment grids, after the beta convolution, and per occupied cell.
  mutable std::vector<double> s0_, s1_, s2_, t0_, t1_, t2_, u0_, u1_, u2_;
};

}  // namespace orslam::dynamic::detail
