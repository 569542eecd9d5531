#include "bow/vocabulary.h"

#include <algorithm>
#include <cstring>
#include <limits>

#include <fmt/format.h>

#include "core/error.h"

namespace orslam::bow {

namespace {
constexpr std::uint32_t kNoWord = std::numeric_limits<std::uint32_t>::max();
}

void TrainOptions::validate() const {
  if (k < 2 || k > 255) throw ConfigError(fmt::format("vocabulary: k must be in [2, 255], got {}", k));
  if (levels < 1 || levels > 16) throw ConfigError(fmt::format("vocabulary: levels must be in [1, 16], got {}", levels));
  if (max_iterations < 1) {
    throw ConfigError(fmt::format("vocabulary: max_iterations must be positive, got {}", max_iterations));
  }
}

bool Vocabulary::index_tree() {
  const std::size_t n = child_count_.size();
  if (n < 2 || child_count_[0] == 0) return false;
  first_child_.assign(n, 0);
  word_of_node_.assign(n, kNoWord);
  node_depth_.assign(n, 0);
  // Breadth-first order: the children of node i follow those of node i - 1.
  std::size_t next = 1;
  std::uint32_t words = 0;
  for (std::size_t node = 0; node < n; ++node) {
    if (node > 0 && node >= next) return false;  // node never reached as a child
    first_child_[node] = static_cast<std::uint32_t>(next);
    if (child_count_[node] == 0) {
      word_of_node_[node] = words++;
      continue;
    }
    if (node_depth_[node] >= levels_ || child_count_[node] > k_) return false;
    if (next + child_count_[node] > n) return false;
    for (std::size_t c = next; c < next + child_count_[node]; ++c) {
      node_depth_[c] = static_cast<std::uint8_t>(node_depth_[node] + 1);
    }
    next += child_count_[node];
  }
  return next == n && words == word_weights_.size();
}

std::uint32_t Vocabulary::descend(const Descriptor& descriptor, int feature_depth,
                                  std::uint32_t& feature_node) const {
  std::uint32_t node = 0;
  feature_node = 0;
  while (child_count_[node] > 0) {
    const std::uint32_t first = first_child_[node];
    const std::uint32_t last = first + child_count_[node];
    std::uint32_t best = first;
    int best_distance = hamming(descriptor, node_descriptors_[first]);
    for (std::uint32_t child = first + 1; child < last; ++child) {
      const int distance = hamming(descriptor, node_descriptors_[child]);
      if (distance < best_distance) {
        best_distance = distance;
        best = child;
      }
    }
    node = best;
    if (node_depth_[node] == feature_depth) feature_node = node;
  }
  if (feature_node == 0) feature_node = node;  // leaf shallower than feature_depth
  return word_of_node_[node];
}

std::uint32_t Vocabulary::word_of(const Descriptor& descriptor) const {
  if (empty()) throw Error("vocabulary: word_of on an empty vocabulary");
  std::uint32_t unused = 0;
  return descend(descriptor, levels_, unused);
}

void Vocabulary::transform(const cv::Mat& descriptors, BowVector& bow, FeatureVector& features, int levels_up) const {
  transform_impl(descriptors, bow, &features, levels_up);
}

void Vocabulary::transform(const cv::Mat& descriptors, BowVector& bow) const {
  transform_impl(descriptors, bow, nullptr, 0);
}

void Vocabulary::transform_impl(const cv::Mat& descriptors, BowVector& bow, FeatureVector* features,
                                int levels_up) const {
  if (empty()) throw Error("vocabulary: transform on an empty vocabulary");
  if (levels_up < 0) throw ConfigError(fmt::format("vocabulary: levels_up must be >= 0, got {}", levels_up));
  check_descriptor_matrix(descriptors, "vocabulary transform");
  bow.clear();
  if (features != nullptr) features->clear();
  const int feature_depth = std::max(1, levels_ - levels_up);
  bow.reserve(static_cast<std::size_t>(descriptors.rows));
  for (int row = 0; row < descriptors.rows; ++row) {
    Descriptor descriptor;
    std::memcpy(descriptor.data(), descriptors.ptr<std::uint8_t>(row), kDescriptorBytes);
    std::uint32_t feature_node = 0;
    const std::uint32_t word = descend(descriptor, feature_depth, feature_node);
    if (features != nullptr) (*features)[feature_node].push_back(static_cast<std::uint32_t>(row));
    const double weight = word_weights_[word];
    if (weight > 0.0) bow.emplace_back(word, weight);
  }
  // Term frequency times idf: sum the weights of repeated words, then L1-normalize.
  std::sort(bow.begin(), bow.end());
  std::size_t out = 0;
  double total = 0.0;
  for (std::size_t i = 0; i < bow.size(); ++i) {
    if (out > 0 && bow[out - 1].first == bow[i].first) {
      bow[out - 1].second += bow[i].second;
    } else {
      bow[out++] = bow[i];
    }
    total += bow[i].second;
  }
  bow.resize(out);
  for (auto& entry : bow) entry.second /= total;
}

}  // namespace orslam::bow
