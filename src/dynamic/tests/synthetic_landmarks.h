#pragma once
// Synthetic landmark sets with known static/dynamic labels for the LC-CRF tests and benchmark:
// static landmarks spread over a 640x480 image with good long-term cues, and people as upright
// ellipses (80 x 200 px) filled with landmarks with poor cues (high alpha and gamma, few
// observations). A person occludes the static landmarks behind it. The cue distributions
// overlap, so that some of each class look like the other.
#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

#include "dynamic/dynamic_labelling.h"

namespace orslam::dynamic::synthetic {

struct SyntheticLandmarks {
  std::vector<LandmarkCues> cues;
  std::vector<std::uint8_t> is_dynamic;  // ground truth
};

struct SyntheticOptions {
  int static_count = 900;
  int people = 2;
  int landmarks_per_person = 50;
  double width = 640.0, height = 480.0;
  // Landmarks whose alpha and gamma are drawn from the other class (noisy unaries: bad matches,
  // a person standing still); beta, the track length, stays true to the class.
  double swapped_cue_fraction = 0.0;
};

inline SyntheticLandmarks make_synthetic_landmarks(const SyntheticOptions& options, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> x(0.0, options.width), y(0.0, options.height);
  std::normal_distribution<double> static_alpha(1.0, 0.3), static_gamma(0.2, 0.1);
  std::uniform_int_distribution<int> static_beta(5, 20);
  std::normal_distribution<double> dynamic_alpha(3.5, 1.2), dynamic_gamma(1.5, 0.8);
  std::uniform_real_distribution<double> unit01(0.0, 1.0);
  std::uniform_int_distribution<int> dynamic_beta(1, 4);
  std::vector<Eigen::Vector2d> centres;
  for (int p = 0; p < options.people; ++p) centres.emplace_back(x(rng), y(rng));
  auto inside_person = [&](const Eigen::Vector2d& pixel, const Eigen::Vector2d& centre) {
    const Eigen::Vector2d d = pixel - centre;
    return (d.x() / 40.0) * (d.x() / 40.0) + (d.y() / 100.0) * (d.y() / 100.0) <= 1.0;
  };
  std::bernoulli_distribution swapped(options.swapped_cue_fraction);
  auto draw_cues = [&](LandmarkCues& c, bool dynamic) {
    c.beta = dynamic ? dynamic_beta(rng) : static_beta(rng);
    if (swapped(rng)) dynamic = !dynamic;
    c.alpha = std::max(0.0, dynamic ? dynamic_alpha(rng) : static_alpha(rng));
    c.gamma = std::max(0.0, dynamic ? dynamic_gamma(rng) : static_gamma(rng));
  };
  SyntheticLandmarks set;
  while (static_cast<int>(set.cues.size()) < options.static_count) {
    LandmarkCues c;
    c.pixel = {x(rng), y(rng)};
    if (std::any_of(centres.begin(), centres.end(), [&](const auto& centre) { return inside_person(c.pixel, centre); })) {
      continue;  // occluded
    }
    draw_cues(c, false);
    set.cues.push_back(c);
    set.is_dynamic.push_back(0);
  }
  for (const Eigen::Vector2d& centre : centres) {
    for (int i = 0; i < options.landmarks_per_person;) {
      LandmarkCues c;
      c.pixel = centre + Eigen::Vector2d{40.0 * (2.0 * unit01(rng) - 1.0), 100.0 * (2.0 * unit01(rng) - 1.0)};
      if (!inside_person(c.pixel, centre) || c.pixel.x() < 0.0 || c.pixel.y() < 0.0 || c.pixel.x() >= options.width ||
          c.pixel.y() >= options.height) {
        continue;
      }
      draw_cues(c, true);
      set.cues.push_back(c);
      set.is_dynamic.push_back(1);
      ++i;
    }
  }
  return set;
}

struct PrecisionRecall {
  double precision = 0.0, recall = 0.0;  // of the dynamic label
};

inline PrecisionRecall precision_recall(const std::vector<std::uint8_t>& truth, const std::vector<std::uint8_t>& found) {
  int tp = 0, fp = 0, fn = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    if (found[i] && truth[i]) ++tp;
    if (found[i] && !truth[i]) ++fp;
    if (!found[i] && truth[i]) ++fn;
  }
  PrecisionRecall pr;
  pr.precision = tp + fp > 0 ? static_cast<double>(tp) / (tp + fp) : 1.0;
  pr.recall = tp + fn > 0 ? static_cast<double>(tp) / (tp + fn) : 1.0;
  return pr;
}

}  // namespace orslam::dynamic::synthetic
