#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>

#include "core/error.h"
#include "dynamic/dynamic_labelling.h"
#include "dynamic/lc_crf.h"
#include "dynamic/tests/synthetic_landmarks.h"

namespace orslam::dynamic {
namespace {

using synthetic::make_synthetic_landmarks;
using synthetic::precision_recall;
using synthetic::SyntheticOptions;

LandmarkCues cues(double alpha, int beta, double gamma, double x = 100.0, double y = 100.0) {
  LandmarkCues c;
  c.alpha = alpha;
  c.beta = beta;
  c.gamma = gamma;
  c.pixel = {x, y};
  return c;
}

TEST(Unary, CuesAtOrBetterThanTheMeanAreFullyStaticConsistent) {
  const CrfOptions o;
  EXPECT_DOUBLE_EQ(detail::unary_static_probability(cues(o.mu_alpha, 6, o.mu_gamma), o), o.confidence);
  EXPECT_DOUBLE_EQ(detail::unary_static_probability(cues(0.2, 30, 0.0), o), o.confidence);
  // Unknown gamma is left out.
  EXPECT_DOUBLE_EQ(detail::unary_static_probability(cues(0.5, 10, -1.0), o), o.confidence);
}

TEST(Unary, CuesManySigmasWorseAreDynamic) {
  const CrfOptions o;
  const double low = 1.0 - o.confidence;
  EXPECT_NEAR(detail::unary_static_probability(cues(o.mu_alpha + 6 * o.sigma_alpha, 10, 0.1), o), low, 1e-6);
  EXPECT_NEAR(detail::unary_static_probability(cues(1.0, 0, 0.1), o), low, 1e-3);  // 3.6 sigmas too few
  EXPECT_NEAR(detail::unary_static_probability(cues(1.0, 10, o.mu_gamma + 6 * o.sigma_gamma), o), low, 1e-6);
}

TEST(Unary, OneSigmaWorseIsTheGaussianAtOneSigma) {
  const CrfOptions o;
  const double l = std::exp(-0.5);
  const double expected = o.confidence * l + (1.0 - o.confidence) * (1.0 - l);
  EXPECT_NEAR(detail::unary_static_probability(cues(o.mu_alpha + o.sigma_alpha, 10, 0.0), o), expected, 1e-12);
  EXPECT_NEAR(detail::unary_static_probability(cues(1.0, 10, o.mu_gamma + o.sigma_gamma), o), expected, 1e-12);
  // Two cues one sigma off multiply.
  const double l2 = std::exp(-1.0);
  EXPECT_NEAR(detail::unary_static_probability(cues(o.mu_alpha + o.sigma_alpha, 10, o.mu_gamma + o.sigma_gamma), o),
              o.confidence * l2 + (1.0 - o.confidence) * (1.0 - l2), 1e-12);
}

TEST(Unary, MonotoneInEachCue) {
  const CrfOptions o;
  double previous = 1.0;
  for (double alpha = 0.0; alpha < 6.0; alpha += 0.25) {
    const double p = detail::unary_static_probability(cues(alpha, 10, 0.1), o);
    EXPECT_LE(p, previous + 1e-15);
    previous = p;
  }
  previous = 0.0;
  for (int beta = 0; beta < 12; ++beta) {
    const double p = detail::unary_static_probability(cues(1.0, beta, 0.1), o);
    EXPECT_GE(p, previous - 1e-15);
    previous = p;
  }
}

TEST(Unary, YoungLandmarkIsJudgedByTheKeyframesItCouldHave) {
  const CrfOptions o;
  const double mature = detail::unary_static_probability(cues(1.0, 10, 0.1), o);
  LandmarkCues young = cues(1.0, 1, 0.1);
  const double unknown_age = detail::unary_static_probability(young, o);
  young.beta_possible = 1;  // made at the newest keyframe: one observation is all it can have
  EXPECT_DOUBLE_EQ(detail::unary_static_probability(young, o), mature);
  EXPECT_LT(unknown_age, 0.5);
  young.beta_possible = 20;  // twenty keyframes old and seen once: beta speaks against it again
  EXPECT_DOUBLE_EQ(detail::unary_static_probability(young, o), unknown_age);
}

// Worst precision and recall of the dynamic label over seeds 1..10.
synthetic::PrecisionRecall worst_over_seeds(const SyntheticOptions& scene, const CrfOptions& crf) {
  synthetic::PrecisionRecall worst{1.0, 1.0};
  for (std::uint32_t seed = 1; seed <= 10; ++seed) {
    const auto set = make_synthetic_landmarks(scene, seed);
    const CrfResult result = label_landmarks(set.cues, crf);
    EXPECT_EQ(result.is_dynamic.size(), set.cues.size());
    const auto pr = precision_recall(set.is_dynamic, result.is_dynamic);
    worst.precision = std::min(worst.precision, pr.precision);
    worst.recall = std::min(worst.recall, pr.recall);
  }
  return worst;
}

CrfOptions unary_only() {
  CrfOptions o;
  o.iterations = 0;
  o.static_threshold = 0.5;  // the unary alone never exceeds its confidence 0.7
  return o;
}

TEST(LcCrf, SyntheticPeopleAreFoundWithHighPrecisionAndRecall) {
  const auto crf = worst_over_seeds(SyntheticOptions{}, CrfOptions{});
  std::cout << "LC-CRF, 900 static + 2 people x 50, 10 seeds: worst precision " << crf.precision << ", worst recall "
            << crf.recall << "\n";
  EXPECT_GE(crf.precision, 0.9);
  EXPECT_GE(crf.recall, 0.9);
}

TEST(LcCrf, PairwiseTermsBeatTheUnaryWhenCuesAreNoisy) {
  SyntheticOptions scene;
  scene.swapped_cue_fraction = 0.15;  // 15% of landmarks carry the other class's alpha and gamma
  const auto crf = worst_over_seeds(scene, CrfOptions{});
  const auto unary = worst_over_seeds(scene, unary_only());
  std::cout << "15% swapped cues, 10 seeds: LC-CRF worst precision " << crf.precision << ", recall " << crf.recall
            << "; unary alone " << unary.precision << ", " << unary.recall << "\n";
  EXPECT_GE(crf.precision, 0.85);
  EXPECT_GE(crf.recall, 0.9);
  EXPECT_GT(crf.precision, unary.precision + 0.2);
  EXPECT_GE(crf.recall, unary.recall - 0.05);
}

TEST(LcCrf, PairwiseTermFixesIsolatedNoisyUnariesInsideAStaticRegion) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> x(0.0, 640.0), y(0.0, 480.0);
  std::uniform_int_distribution<int> beta(6, 20);
  std::vector<LandmarkCues> set;
  for (int i = 0; i < 600; ++i) set.push_back(cues(1.0, beta(rng), 0.2, x(rng), y(rng)));
  // A few static landmarks with a bad reprojection error or epipolar distance (noise, a bad match).
  const std::vector<std::size_t> noisy = {3, 50, 111, 400, 599};
  set[3].alpha = 3.5;
  set[50].gamma = 1.5;
  set[111].alpha = 3.0;
  set[111].gamma = 1.0;
  set[400].beta = 2;
  set[599].gamma = 2.0;
  for (std::size_t i : noisy) ASSERT_LT(detail::unary_static_probability(set[i], {}), 0.5);
  const CrfResult result = label_landmarks(set);
  for (std::size_t i : noisy) {
    EXPECT_FALSE(result.is_dynamic[i]) << "landmark " << i << " p = " << result.static_probability[i];
  }
}

TEST(LcCrf, PairwiseTermFixesIsolatedStaticLookingLandmarksInsideAPerson) {
  SyntheticOptions options;
  options.people = 1;
  options.landmarks_per_person = 80;
  auto set = make_synthetic_landmarks(options, 3);
  // Some of the person's landmarks happen to have static-looking epipolar and reprojection cues
  // (moving along their epipolar line, short-lived).
  std::vector<std::size_t> noisy;
  for (std::size_t i = set.cues.size() - 80; i < set.cues.size(); i += 10) {
    set.cues[i].alpha = 1.2;
    set.cues[i].gamma = 0.2;
    set.cues[i].beta = 4;
    noisy.push_back(i);
  }
  for (std::size_t i : noisy) ASSERT_GT(detail::unary_static_probability(set.cues[i], {}), 0.5);
  const CrfResult result = label_landmarks(set.cues);
  for (std::size_t i : noisy) {
    EXPECT_TRUE(result.is_dynamic[i]) << "landmark " << i << " p = " << result.static_probability[i];
  }
}

TEST(LcCrf, FastInferenceMatchesBruteForce) {
  double worst = 0.0;
  int label_differences = 0;
  for (std::uint32_t seed = 11; seed <= 13; ++seed) {
    SyntheticOptions options;
    options.static_count = 400;
    options.people = 3;
    options.landmarks_per_person = 40;
    const auto set = make_synthetic_landmarks(options, seed);
    // Weaker couplings keep more probabilities away from 0 and 1, where differences would show.
    for (double scale : {1.0, 0.02}) {
      CrfOptions o;
      o.weight_cue_kernel *= scale;
      o.weight_position_kernel *= scale;
      const CrfResult fast = label_landmarks(set.cues, o);
      const CrfResult exact = detail::label_landmarks_brute_force(set.cues, o);
      for (std::size_t i = 0; i < set.cues.size(); ++i) {
        worst = std::max(worst, std::abs(fast.static_probability[i] - exact.static_probability[i]));
        label_differences += fast.is_dynamic[i] != exact.is_dynamic[i];
      }
    }
  }
  std::cout << "fast vs brute-force inference: max |p difference| " << worst << ", label differences "
            << label_differences << "\n";
  EXPECT_LT(worst, 1e-3);
  EXPECT_EQ(label_differences, 0);
}

TEST(LcCrf, AYoungMapIsNotAllDynamic) {
  // Right after initialization every track is short (beta 1..3); a walking person is still found.
  SyntheticOptions scene;
  scene.people = 1;
  auto set = make_synthetic_landmarks(scene, 5);
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> young(1, 3);
  for (LandmarkCues& c : set.cues) c.beta = young(rng);
  const auto pr = precision_recall(set.is_dynamic, label_landmarks(set.cues).is_dynamic);
  EXPECT_GE(pr.precision, 0.9);
  EXPECT_GE(pr.recall, 0.9);
  // Without the cap, Du et al.'s mu_beta calls everything dynamic.
  CrfOptions fixed;
  fixed.beta_from_map_age = false;
  const CrfResult all = label_landmarks(set.cues, fixed);
  EXPECT_EQ(std::count(all.is_dynamic.begin(), all.is_dynamic.end(), 1), static_cast<long>(set.cues.size()));
}

TEST(LcCrf, EmptyInputGivesEmptyResult) {
  const CrfResult result = label_landmarks({});
  EXPECT_TRUE(result.static_probability.empty());
  EXPECT_TRUE(result.is_dynamic.empty());
}

TEST(LcCrf, InvalidCuesThrow) {
  std::vector<LandmarkCues> set = {cues(1.0, 5, 0.1), cues(-1.0, 5, 0.1)};
  EXPECT_THROW(label_landmarks(set), DegenerateInputError);
  set[1] = cues(1.0, -2, 0.1);
  EXPECT_THROW(label_landmarks(set), DegenerateInputError);
  set[1] = cues(1.0, 5, std::nan(""));
  EXPECT_THROW(label_landmarks(set), DegenerateInputError);
  set[1] = cues(1.0, 5, 0.1, INFINITY, 0.0);
  EXPECT_THROW(label_landmarks(set), DegenerateInputError);
}

TEST(CrfOptions, DefaultsAreValidAndBadValuesThrow) {
  EXPECT_NO_THROW(CrfOptions{}.validate());
  auto expect_invalid = [](auto modify) {
    CrfOptions o;
    modify(o);
    EXPECT_THROW(o.validate(), ConfigError);
    EXPECT_THROW(label_landmarks({}, o), ConfigError);
  };
  expect_invalid([](CrfOptions& o) { o.sigma_alpha = 0.0; });
  expect_invalid([](CrfOptions& o) { o.sigma_beta = -1.0; });
  expect_invalid([](CrfOptions& o) { o.sigma_gamma = 0.0; });
  expect_invalid([](CrfOptions& o) { o.mu_alpha = std::nan(""); });
  expect_invalid([](CrfOptions& o) { o.static_threshold = 1.0; });
  expect_invalid([](CrfOptions& o) { o.static_threshold = 0.0; });
  expect_invalid([](CrfOptions& o) { o.confidence = 0.4; });
  expect_invalid([](CrfOptions& o) { o.confidence = 1.0; });
  expect_invalid([](CrfOptions& o) { o.weight_cue_kernel = -1.0; });
  expect_invalid([](CrfOptions& o) { o.weight_position_kernel = -0.1; });
  expect_invalid([](CrfOptions& o) { o.sigma_position_px = 0.0; });
  expect_invalid([](CrfOptions& o) { o.sigma_alpha_kernel = 0.0; });
  expect_invalid([](CrfOptions& o) { o.sigma_beta_kernel = 0.0; });
  expect_invalid([](CrfOptions& o) { o.cue_kernel_saturation = 0.0; });
  expect_invalid([](CrfOptions& o) { o.iterations = -1; });
}

}  // namespace
}  // namespace orslam::dynamic
