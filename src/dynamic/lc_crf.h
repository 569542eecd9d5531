#pragma once
// Pieces of the LC-CRF exposed for tests: the unary and the O(N^2) reference inference.
#include <span>

#include "dynamic/dynamic_labelling.h"

namespace orslam::dynamic::detail {

// Static probability of one landmark from its cues alone (before the pairwise terms).
double unary_static_probability(const LandmarkCues& cues, const CrfOptions& options);

// The same mean-field inference as label_landmarks with every kernel summed exactly over
// all pairs, O(N^2) per iteration: the reference the fast kernels are tested against.
CrfResult label_landmarks_brute_force(std::span<const LandmarkCues> cues, const CrfOptions& options = {});

}  // namespace orslam::dynamic::detail
