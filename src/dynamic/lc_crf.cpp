// LC-CRF of Du et al. ("Accurate dynamic SLAM using CRF-based long-term consistency",
// IEEE TVCG 2022), as we understand it, over the landmarks matched in the current frame.
//
// Labels x_i in {static, dynamic}; energy (Du et al.'s CRF energy, in the dense-CRF form of
// Kraehenbuehl and Koltun 2011, which they build on):
//   E(x) = sum_i psi_u(x_i) + sum_{i<j} mu(x_i, x_j) [w_c k_c(f_i, f_j) + w_p k_p(f_i, f_j)],
// mu = Potts ([x_i != x_j]), k_c the Gaussian kernel on the long-term cues (alpha, beta) and
// k_p the Gaussian kernel on image position.
//
// Unary. Du et al. model each cue of a static landmark as a Gaussian (alpha: mean reprojection
// error over the observing keyframes, beta: number of observations, gamma: epipolar distance to
// a reference frame). Only one side of each Gaussian speaks against being static: a reprojection
// error or epipolar distance below the mean, or more observations than the mean, is what a
// well-behaved static point shows. So each cue's static-consistency is its one-sided likelihood
// relative to the peak,
//   l_c = exp(-z_c^2 / 2),  z_alpha = max(0, (alpha - mu_alpha) / sigma_alpha),
//   z_beta = max(0, (mu_beta - beta) / sigma_beta), z_gamma = max(0, (gamma - mu_gamma) / sigma_gamma),
// and the cues, taken as independent, multiply: l = l_alpha * l_beta * l_gamma (gamma left out when
// unknown). l = 1 is fully static-consistent, a cue several sigmas on the wrong side drives l to 0.
// Du et al.'s mu_beta = 5.4 describes a mature map. Early on (or after a move into new space)
// every track is short, and beta would call the whole frame dynamic; so, by default, mu_beta is
// capped by the median beta of the frame's landmarks (a person is a minority of them).
// Per landmark, it is also capped by beta_possible, the keyframes since the landmark was created:
// a static landmark made at the newest keyframe has one observation and could not have more. Without
// this cap, every landmark made in new space looked dynamic until it had aged over mu_beta
// keyframes (on static TUM fr3 teddy, half of the remaining false rejections had beta <= 2).
// The confidence c says how far the unary is trusted (the "ground-truth probability" of dense-CRF
// unaries): P_u(static) = c l + (1 - c)(1 - l), in [1 - c, c]; psi_u(x) = -log P_u(x).
// With c = 0.7 < static threshold 0.8 no landmark is static from its own cues alone: it takes
// the agreement of landmarks near it in the image or in cue space.
//
// Inference: mean-field (Kraehenbuehl and Koltun, eq. 4 with the Potts model),
//   Q_i(x) ~ exp(-psi_u(x) - sum_m w_m sum_{j != i} k_m(f_i, f_j) Q_j(x' != x)),
// which for two labels reads, in log-odds,
//   logit Q_i(static) = logit P_u(static) + sum_m w_m / n_m(i) sum_{j != i} k_m(f_i, f_j) (2 Q_j(static) - 1),
// started from Q = P_u and run for `iterations` parallel updates. A landmark is static when
// Q_i(static) > static_threshold.
// n_m(i) = 1 + sum_{j != i} k_m(f_i, f_j) is our addition: the kernel mass around landmark i.
// Over image pixels (dense CRF) that mass is nearly constant, but over 100..1500 landmarks it is
// not, and the (alpha, beta) kernel gathers hundreds of static landmarks: unnormalized, that sum
// outweighs everything else and labels every landmark with static-looking (alpha, beta) static
// whatever its neighbours in the image (in our synthetic tests, recall of people fell to 0.74 and
// static-looking features on a person stayed static). Normalized, w_m is the log-odds a landmark
// gets when all its kernel neighbours agree, the same for any number of landmarks, and a
// landmark without neighbours keeps its unary.
#include "dynamic/lc_crf.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>

#include "core/error.h"
#include "dynamic/crf_kernels.h"

namespace orslam::dynamic {
namespace {

void require(bool condition, const std::string& what) {
  if (!condition) throw ConfigError("CrfOptions: " + what);
}

void check_cues(std::span<const LandmarkCues> cues) {
  for (std::size_t i = 0; i < cues.size(); ++i) {
    const LandmarkCues& c = cues[i];
    if (!std::isfinite(c.alpha) || c.alpha < 0.0 || c.beta < 0 || !std::isfinite(c.gamma) ||
        !c.pixel.allFinite()) {
      throw DegenerateInputError("label_landmarks: landmark " + std::to_string(i) + " has invalid cues (alpha " +
                                 std::to_string(c.alpha) + ", beta " + std::to_string(c.beta) + ", gamma " +
                                 std::to_string(c.gamma) + ")");
    }
  }
}

double logit(double p) { return std::log(p / (1.0 - p)); }
double sigmoid(double x) { return 1.0 / (1.0 + std::exp(-x)); }

// out_i = sum_{j != i} k(i, j) v_j; overwrites out.
using Kernel = std::function<void(std::span<const double> v, std::span<double> out)>;

// The options with mu_beta capped by the median beta (CrfOptions::beta_from_map_age).
CrfOptions for_map_age(std::span<const LandmarkCues> cues, const CrfOptions& options) {
  CrfOptions effective = options;
  if (!options.beta_from_map_age || cues.empty()) return effective;
  std::vector<int> beta(cues.size());
  for (std::size_t i = 0; i < cues.size(); ++i) beta[i] = cues[i].beta;
  const auto middle = beta.begin() + static_cast<std::ptrdiff_t>(beta.size() / 2);
  std::nth_element(beta.begin(), middle, beta.end());
  effective.mu_beta = std::min(options.mu_beta, static_cast<double>(*middle));
  return effective;
}

CrfResult mean_field(std::span<const LandmarkCues> cues, const CrfOptions& crf_options, const Kernel& position,
                     const Kernel& cue) {
  const CrfOptions options = for_map_age(cues, crf_options);
  const std::size_t n = cues.size();
  std::vector<double> unary_logit(n), q(n), v(n, 1.0), position_norm(n), cue_norm(n), position_message(n),
      cue_message(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double p = detail::unary_static_probability(cues[i], options);
    unary_logit[i] = logit(p);
    q[i] = p;
  }
  // Kernel mass around each landmark, for the normalization (1 + sum_j k(i, j)).
  position(v, position_norm);
  cue(v, cue_norm);
  for (std::size_t i = 0; i < n; ++i) {
    position_norm[i] = options.weight_position_kernel / (1.0 + position_norm[i]);
    cue_norm[i] = options.weight_cue_kernel / (1.0 + cue_norm[i]);
  }
  for (int iteration = 0; iteration < options.iterations; ++iteration) {
    for (std::size_t i = 0; i < n; ++i) v[i] = 2.0 * q[i] - 1.0;
    position(v, position_message);
    cue(v, cue_message);
    for (std::size_t i = 0; i < n; ++i) {
      q[i] = sigmoid(unary_logit[i] + position_norm[i] * position_message[i] + cue_norm[i] * cue_message[i]);
    }
  }
  CrfResult result;
  result.static_probability = q;
  result.is_dynamic.resize(n);
  for (std::size_t i = 0; i < n; ++i) result.is_dynamic[i] = q[i] > options.static_threshold ? 0 : 1;
  return result;
}

}  // namespace

void CrfOptions::validate() const {
  require(std::isfinite(mu_alpha) && std::isfinite(mu_beta) && std::isfinite(mu_gamma), "means must be finite");
  require(sigma_alpha > 0.0 && sigma_beta > 0.0 && sigma_gamma > 0.0, "unary sigmas must be > 0");
  require(static_threshold > 0.0 && static_threshold < 1.0, "static_threshold must be in (0, 1)");
  require(confidence >= 0.5 && confidence < 1.0, "confidence must be in [0.5, 1)");
  require(weight_cue_kernel >= 0.0 && weight_position_kernel >= 0.0, "kernel weights must be >= 0");
  require(sigma_position_px > 0.0 && sigma_alpha_kernel > 0.0 && sigma_beta_kernel > 0.0,
          "kernel sigmas must be > 0");
  require(cue_kernel_saturation > 0.0, "cue_kernel_saturation must be > 0");
  require(iterations >= 0 && iterations <= 100, "iterations must be in [0, 100]");
}

namespace detail {

double unary_static_probability(const LandmarkCues& cues, const CrfOptions& options) {
  const double z_alpha = std::max(0.0, (cues.alpha - options.mu_alpha) / options.sigma_alpha);
  const double mu_beta = cues.beta_possible > 0 ? std::min(options.mu_beta, static_cast<double>(cues.beta_possible))
                                                : options.mu_beta;
  const double z_beta = std::max(0.0, (mu_beta - cues.beta) / options.sigma_beta);
  const double z_gamma = cues.gamma < 0.0 ? 0.0 : std::max(0.0, (cues.gamma - options.mu_gamma) / options.sigma_gamma);
  const double l = std::exp(-0.5 * (z_alpha * z_alpha + z_beta * z_beta + z_gamma * z_gamma));
  return options.confidence * l + (1.0 - options.confidence) * (1.0 - l);
}

CrfResult label_landmarks_brute_force(std::span<const LandmarkCues> cues, const CrfOptions& options) {
  options.validate();
  check_cues(cues);
  const std::vector<KernelFeatures> f = kernel_features(cues, options);
  const double sp2 = options.sigma_position_px * options.sigma_position_px;
  const double sa2 = options.sigma_alpha_kernel * options.sigma_alpha_kernel;
  const double sb2 = options.sigma_beta_kernel * options.sigma_beta_kernel;
  auto position = [&](std::span<const double> v, std::span<double> out) {
    for (std::size_t i = 0; i < f.size(); ++i) {
      double sum = 0.0;
      for (std::size_t j = 0; j < f.size(); ++j) {
        if (j != i) sum += std::exp(-(f[i].pixel - f[j].pixel).squaredNorm() / (2.0 * sp2)) * v[j];
      }
      out[i] = sum;
    }
  };
  auto cue = [&](std::span<const double> v, std::span<double> out) {
    for (std::size_t i = 0; i < f.size(); ++i) {
      double sum = 0.0;
      for (std::size_t j = 0; j < f.size(); ++j) {
        const double da = f[i].alpha - f[j].alpha;
        const double db = f[i].beta - f[j].beta;
        if (j != i) sum += std::exp(-da * da / (2.0 * sa2) - db * db / (2.0 * sb2)) * v[j];
      }
      out[i] = sum;
    }
  };
  return mean_field(cues, options, position, cue);
}

}  // namespace detail

CrfResult label_landmarks(std::span<const LandmarkCues> cues, const CrfOptions& options) {
  options.validate();
  check_cues(cues);
  const std::vector<detail::KernelFeatures> f = detail::kernel_features(cues, options);
  // Kept per thread so that their storage (the position kernel's edges: ~0.6 MB at 1000
  // landmarks) is reused frame after frame instead of being mapped afresh.
  thread_local detail::PositionKernel position;
  thread_local detail::CueKernel cue;
  position.rebuild(f, options.sigma_position_px);
  cue.rebuild(f, detail::max_kernel_alpha(options), detail::max_kernel_beta(options), options.sigma_alpha_kernel,
              options.sigma_beta_kernel);
  return mean_field(
      cues, options, [&](std::span<const double> v, std::span<double> out) { position.apply(v, out); },
      [&](std::span<const double> v, std::span<double> out) { cue.apply(v, out); });
}

}  // namespace orslam::dynamic
