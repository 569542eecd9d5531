#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include "dynamic/crf_kernels.h"
#include "dynamic/tests/synthetic_landmarks.h"

namespace orslam::dynamic::detail {
namespace {

std::vector<KernelFeatures> random_features(std::uint32_t seed) {
  synthetic::SyntheticOptions options;
  options.static_count = 500;
  options.people = 3;
  options.landmarks_per_person = 60;
  return kernel_features(synthetic::make_synthetic_landmarks(options, seed).cues, CrfOptions{});
}

std::vector<double> random_vector(std::size_t n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> v(n);
  for (double& x : v) x = u(rng);
  return v;
}

TEST(PositionKernel, MatchesBruteForceSums) {
  const double sigma = 18.0;
  for (std::uint32_t seed = 1; seed <= 3; ++seed) {
    const auto f = random_features(seed);
    const auto v = random_vector(f.size(), seed);
    const PositionKernel kernel(f, sigma);
    std::vector<double> out(f.size());
    kernel.apply(v, out);
    double worst = 0.0;
    for (std::size_t i = 0; i < f.size(); ++i) {
      double sum = 0.0;
      for (std::size_t j = 0; j < f.size(); ++j) {
        if (j != i) sum += std::exp(-(f[i].pixel - f[j].pixel).squaredNorm() / (2.0 * sigma * sigma)) * v[j];
      }
      worst = std::max(worst, std::abs(out[i] - sum));
    }
    EXPECT_LT(worst, 1e-4) << "seed " << seed;
    EXPECT_GT(kernel.edge_count(), f.size());  // the kernel has neighbours to work with
  }
}

TEST(CueKernel, MatchesBruteForceSums) {
  const CrfOptions o;
  double worst_relative = 0.0;
  for (std::uint32_t seed = 1; seed <= 3; ++seed) {
    const auto f = random_features(seed);
    const auto v = random_vector(f.size(), seed + 100);
    const CueKernel kernel(f, max_kernel_alpha(o), max_kernel_beta(o), o.sigma_alpha_kernel, o.sigma_beta_kernel);
    std::vector<double> out(f.size()), ones(f.size(), 1.0), count(f.size());
    kernel.apply(v, out);
    kernel.apply(ones, count);
    for (std::size_t i = 0; i < f.size(); ++i) {
      double sum = 0.0, total = 0.0;
      for (std::size_t j = 0; j < f.size(); ++j) {
        if (j == i) continue;
        const double da = (f[i].alpha - f[j].alpha) / o.sigma_alpha_kernel;
        const double db = (f[i].beta - f[j].beta) / o.sigma_beta_kernel;
        const double k = std::exp(-0.5 * (da * da + db * db));
        sum += k * v[j];
        total += k;
      }
      // Error relative to the total kernel mass at i (what the message is made of).
      worst_relative = std::max(worst_relative, std::abs(out[i] - sum) / std::max(total, 1.0));
      EXPECT_NEAR(count[i], total, 2.5e-4 * std::max(total, 1.0));
    }
  }
  std::cout << "cue kernel: worst error relative to kernel mass " << worst_relative << "\n";
  EXPECT_LT(worst_relative, 2.5e-4);  // second-order expansion in bins of sigma / 8
}

TEST(CueKernel, ClampsCuesToTheSaturation) {
  CrfOptions o;
  std::vector<LandmarkCues> cues(2);
  cues[0].alpha = 100.0;
  cues[0].beta = 1000;
  cues[1].alpha = 0.5;
  const auto f = kernel_features(cues, o);
  EXPECT_DOUBLE_EQ(f[0].alpha, max_kernel_alpha(o));
  EXPECT_EQ(f[0].beta, max_kernel_beta(o));
  EXPECT_DOUBLE_EQ(f[1].alpha, 0.5);
  EXPECT_EQ(f[1].beta, 0);
}

}  // namespace
}  // namespace orslam::dynamic::detail
