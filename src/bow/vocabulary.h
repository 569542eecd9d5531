#pragma once
// Vocabulary tree over 256-bit binary descriptors (DBoW2, Galvez-Lopez and Tardos
// 2012): hierarchical k-means with k-means++ seeding, Hamming distance and
// majority-bit centroids; the leaves are the words, weighted by their inverse
// document frequency idf_w = log(N / n_w) over the N training images.
// Immutable once built or loaded: const methods may be called from any thread.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "bow/bow_vector.h"
#include "bow/descriptor.h"

namespace orslam::bow {

struct TrainOptions {
  int k = 10;                  // branching factor (children per node)
  int levels = 5;              // depth L of the tree: at most k^L words
  std::uint64_t seed = 1;      // k-means++ seeding; same seed and data give the same vocabulary
  int max_iterations = 20;     // Lloyd iterations per node (stops earlier when assignments settle)
  // Called during training with a stage name ("k-means", "idf"), items done and total; may be empty.
  std::function<void(const std::string& stage, std::size_t done, std::size_t total)> on_progress;

  void validate() const;  // throws ConfigError
};

class Vocabulary {
 public:
  Vocabulary() = default;  // empty: word_count() == 0, transform() throws

  // descriptors_per_image: one N x 32 CV_8U matrix per training image (empty ones
  // are skipped). Throws ConfigError for bad options, DegenerateInputError when there
  // are no descriptors at all.
  static Vocabulary train(const std::vector<cv::Mat>& descriptors_per_image, const TrainOptions& options);

  // Word histogram of one image (TF-IDF, L1-normalized; words of weight 0, which
  // occurred in every training image, are left out) and, for every descriptor, the
  // node at depth max(1, L - levels_up) above its word (its leaf when the leaf is
  // shallower). `features` lists every descriptor, including those of weight-0 words.
  void transform(const cv::Mat& descriptors, BowVector& bow, FeatureVector& features, int levels_up = 4) const;
  void transform(const cv::Mat& descriptors, BowVector& bow) const;

  // Word id of one descriptor.
  std::uint32_t word_of(const Descriptor& descriptor) const;

  static double score(const BowVector& a, const BowVector& b) { return bow::score(a, b); }

  // Compact little-endian binary file (layout in vocabulary_file.cpp). save throws
  // InputError when the file cannot be written; load throws InputError naming the
  // file when it is missing, truncated, of another format or corrupt.
  void save(const std::filesystem::path& path) const;
  static Vocabulary load(const std::filesystem::path& path);

  std::size_t word_count() const { return word_weights_.size(); }
  std::size_t node_count() const { return child_count_.size(); }
  int branching() const { return k_; }
  int levels() const { return levels_; }
  double word_weight(std::uint32_t word) const { return word_weights_.at(word); }
  bool empty() const { return word_weights_.empty(); }

 private:
  // Fills first_child_, word_of_node_ and node_depth_ from child_count_ (nodes in
  // breadth-first order, children of a node contiguous). Returns false when the
  // counts do not describe such a tree.
  bool index_tree();
  std::uint32_t descend(const Descriptor& descriptor, int feature_depth, std::uint32_t& feature_node) const;
  // transform() with the direct index filled only when `features` is not null.
  void transform_impl(const cv::Mat& descriptors, BowVector& bow, FeatureVector* features, int levels_up) const;

  int k_ = 0;
  int levels_ = 0;
  // Per node, breadth-first, node 0 the root (its descriptor unused).
  std::vector<std::uint8_t> child_count_;
  std::vector<Descriptor> node_descriptors_;
  std::vector<std::uint32_t> first_child_;
  std::vector<std::uint32_t> word_of_node_;  // kNoWord for inner nodes
  std::vector<std::uint8_t> node_depth_;
  // Per word (leaves in breadth-first order).
  std::vector<double> word_weights_;
};

}  // namespace orslam::bow
