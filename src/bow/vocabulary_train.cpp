// Vocabulary::train: hierarchical k-means as DBoW2's HKmeansStep, then idf weights.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <deque>
#include <limits>
#include <random>

#include <fmt/format.h>

#include "bow/vocabulary.h"
#include "core/error.h"

namespace orslam::bow {

namespace {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// std::mt19937_64's output is fixed by the standard, the distributions are not:
// draw uniform numbers by hand so that a seed gives the same tree everywhere.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  double uniform01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  std::size_t below(std::size_t n) { return static_cast<std::size_t>(uniform01() * static_cast<double>(n)) % n; }

 private:
  std::mt19937_64 engine_;
};

struct Clusters {
  std::vector<Descriptor> centers;
  std::vector<std::vector<std::uint32_t>> members;
};

std::size_t nearest(const Descriptor& d, const std::vector<Descriptor>& centers) {
  std::size_t best = 0;
  int best_distance = std::numeric_limits<int>::max();
  for (std::size_t c = 0; c < centers.size(); ++c) {
    const int distance = hamming(d, centers[c]);
    if (distance < best_distance) {
      best_distance = distance;
      best = c;
    }
  }
  return best;
}

// k-means++ seeding (Arthur and Vassilvitskii 2007): each next center is drawn with
// probability proportional to the squared distance to the nearest center so far.
std::vector<Descriptor> seed_centers(const std::vector<Descriptor>& all, const std::vector<std::uint32_t>& members,
                                     std::size_t k, Rng& rng) {
  std::vector<Descriptor> centers{all[members[rng.below(members.size())]]};
  std::vector<double> d2(members.size());
  for (std::size_t i = 0; i < members.size(); ++i) {
    const double d = hamming(all[members[i]], centers[0]);
    d2[i] = d * d;
  }
  while (centers.size() < k) {
    double total = 0.0;
    for (const double v : d2) total += v;
    if (total <= 0.0) break;  // every member equals a center already
    const double cut = rng.uniform01() * total;
    std::size_t pick = 0;
    double cumulative = 0.0;
    for (std::size_t i = 0; i < d2.size(); ++i) {
      if (d2[i] <= 0.0) continue;
      pick = i;
      cumulative += d2[i];
      if (cumulative > cut) break;
    }
    centers.push_back(all[members[pick]]);
    for (std::size_t i = 0; i < members.size(); ++i) {
      const double d = hamming(all[members[i]], centers.back());
      d2[i] = std::min(d2[i], d * d);
    }
  }
  return centers;
}

// One k-means step of the hierarchy. With at most k members, each is its own cluster (as DBoW2).
Clusters cluster(const std::vector<Descriptor>& all, const std::vector<std::uint32_t>& members, std::size_t k,
                 int max_iterations, Rng& rng) {
  Clusters out;
  if (members.size() <= k) {
    for (const std::uint32_t m : members) {
      out.centers.push_back(all[m]);
      out.members.push_back({m});
    }
    return out;
  }
  out.centers = seed_centers(all, members, k, rng);
  std::vector<std::size_t> assignment(members.size(), std::numeric_limits<std::size_t>::max());
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    bool changed = false;
    for (std::size_t i = 0; i < members.size(); ++i) {
      const std::size_t c = nearest(all[members[i]], out.centers);
      changed = changed || c != assignment[i];
      assignment[i] = c;
    }
    if (!changed) break;
    out.members.assign(out.centers.size(), {});
    for (std::size_t i = 0; i < members.size(); ++i) out.members[assignment[i]].push_back(members[i]);
    for (std::size_t c = 0; c < out.centers.size(); ++c) {
      if (!out.members[c].empty()) out.centers[c] = majority_centroid(all, out.members[c]);
    }
  }
  // Drop clusters that lost all members.
  Clusters kept;
  for (std::size_t c = 0; c < out.centers.size(); ++c) {
    if (out.members[c].empty()) continue;
    kept.centers.push_back(out.centers[c]);
    kept.members.push_back(std::move(out.members[c]));
  }
  return kept;
}

struct BuildNode {
  Descriptor descriptor{};
  std::vector<std::uint32_t> children;
};

class TreeBuilder {
 public:
  TreeBuilder(const std::vector<Descriptor>& all, const TrainOptions& options) : all_(all), options_(options) {}

  std::vector<BuildNode> build() {
    nodes_.assign(1, BuildNode{});
    std::vector<std::uint32_t> members(all_.size());
    for (std::size_t i = 0; i < members.size(); ++i) members[i] = static_cast<std::uint32_t>(i);
    split(0, members, 0, splitmix64(options_.seed));
    return std::move(nodes_);
  }

 private:
  // Each node draws from its own generator seeded by its path, so the tree does
  // not depend on the order in which subtrees are built.
  void split(std::uint32_t node, const std::vector<std::uint32_t>& members, int depth, std::uint64_t seed) {
    Rng rng(seed);
    Clusters clusters = cluster(all_, members, static_cast<std::size_t>(options_.k), options_.max_iterations, rng);
    if (clusters.centers.size() == 1 && depth > 0) {  // identical descriptors: this node is a word
      report(members.size());
      return;
    }
    const auto first_child = static_cast<std::uint32_t>(nodes_.size());
    for (const Descriptor& center : clusters.centers) {
      nodes_[node].children.push_back(static_cast<std::uint32_t>(nodes_.size()));
      nodes_.push_back(BuildNode{center, {}});
    }
    for (std::size_t c = 0; c < clusters.centers.size(); ++c) {
      const auto& child_members = clusters.members[c];
      if (depth + 1 < options_.levels && child_members.size() > 1) {
        split(first_child + static_cast<std::uint32_t>(c), child_members, depth + 1, splitmix64(seed ^ (c + 1)));
      } else {
        report(child_members.size());
      }
    }
  }

  void report(std::size_t n) {
    done_ += n;
    if (options_.on_progress) options_.on_progress("k-means", done_, all_.size());
  }

  const std::vector<Descriptor>& all_;
  const TrainOptions& options_;
  std::vector<BuildNode> nodes_;
  std::size_t done_ = 0;
};

}  // namespace

Vocabulary Vocabulary::train(const std::vector<cv::Mat>& descriptors_per_image, const TrainOptions& options) {
  options.validate();
  std::vector<Descriptor> all;
  std::vector<std::size_t> image_start{0};
  for (const cv::Mat& image : descriptors_per_image) {
    check_descriptor_matrix(image, "vocabulary training");
    if (image.empty()) continue;
    for (int row = 0; row < image.rows; ++row) {
      Descriptor d;
      std::memcpy(d.data(), image.ptr<std::uint8_t>(row), kDescriptorBytes);
      all.push_back(d);
    }
    image_start.push_back(all.size());
  }
  if (all.empty()) throw DegenerateInputError("vocabulary training: no descriptors in any image");
  if (all.size() > std::numeric_limits<std::uint32_t>::max()) {
    throw DegenerateInputError("vocabulary training: more than 2^32 descriptors");
  }

  const std::vector<BuildNode> tree = TreeBuilder(all, options).build();

  // Breadth-first layout: the children of each node are contiguous and follow
  // those of the nodes before it, so that child counts alone describe the tree.
  Vocabulary vocabulary;
  vocabulary.k_ = options.k;
  vocabulary.levels_ = options.levels;
  std::deque<std::uint32_t> queue{0};
  std::size_t leaves = 0;
  while (!queue.empty()) {
    const BuildNode& node = tree[queue.front()];
    queue.pop_front();
    vocabulary.child_count_.push_back(static_cast<std::uint8_t>(node.children.size()));
    vocabulary.node_descriptors_.push_back(node.descriptor);
    if (node.children.empty()) ++leaves;
    for (const std::uint32_t child : node.children) queue.push_back(child);
  }
  vocabulary.word_weights_.assign(leaves, 0.0);
  if (!vocabulary.index_tree()) throw Error("vocabulary training: internal error, inconsistent tree");

  // idf_w = log(N / n_w), n_w = number of training images with word w. A word no
  // training image reaches by descent (its cluster moved) counts as rarest.
  const std::size_t images = image_start.size() - 1;
  std::vector<std::uint32_t> documents(leaves, 0);
  std::vector<std::size_t> last_image(leaves, std::numeric_limits<std::size_t>::max());
  for (std::size_t image = 0; image < images; ++image) {
    for (std::size_t i = image_start[image]; i < image_start[image + 1]; ++i) {
      std::uint32_t unused = 0;
      const std::uint32_t word = vocabulary.descend(all[i], options.levels, unused);
      if (last_image[word] != image) {
        last_image[word] = image;
        ++documents[word];
      }
    }
    if (options.on_progress) options.on_progress("idf", image + 1, images);
  }
  const double n = static_cast<double>(images);
  for (std::size_t w = 0; w < leaves; ++w) {
    vocabulary.word_weights_[w] = std::log(n / static_cast<double>(std::max<std::uint32_t>(documents[w], 1)));
  }
  return vocabulary;
}

}  // namespace orslam::bow
