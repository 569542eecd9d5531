#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <random>
#include <set>

#include "bow/vocabulary.h"
#include "core/error.h"
#include "texture_data.h"
#include "core/testing/process_scratch.h"

namespace orslam::bow {
namespace {

using testing::texture_images;
using testing::tiny_vocabulary;
using testing::training_descriptors;

std::filesystem::path scratch(const std::string& name) { return test::process_scratch("bow") / name; }

std::vector<char> file_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const std::filesystem::path& path, const std::vector<char>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

const cv::Mat& query_descriptors() {
  static const cv::Mat d = orb_descriptors(texture_images().at(0), OrbOptions{});
  return d;
}

TEST(Vocabulary, TrainedTreeHasBoundedSizeAndIdfWeights) {
  const Vocabulary& v = tiny_vocabulary();
  EXPECT_EQ(v.branching(), 8);
  EXPECT_EQ(v.levels(), 3);
  EXPECT_GT(v.word_count(), 100u);  // the training set has ~24k descriptors, so the tree is nearly full
  EXPECT_LE(v.word_count(), 512u);
  EXPECT_LE(v.node_count(), 1u + 8u + 64u + 512u);
  const double max_idf = std::log(48.0);  // 12 textures x (1 + 3 views)
  bool some_positive = false;
  for (std::uint32_t w = 0; w < v.word_count(); ++w) {
    EXPECT_GE(v.word_weight(w), 0.0);
    EXPECT_LE(v.word_weight(w), max_idf + 1e-12);
    some_positive = some_positive || v.word_weight(w) > 0.0;
  }
  EXPECT_TRUE(some_positive);
}

TEST(Vocabulary, TrainingIsDeterministicForASeed) {
  const std::vector<cv::Mat> data = training_descriptors({0, 1, 2}, 1, 5);
  TrainOptions options;
  options.k = 5;
  options.levels = 3;
  Vocabulary::train(data, options).save(scratch("a.bin"));
  Vocabulary::train(data, options).save(scratch("b.bin"));
  options.seed = 2;
  Vocabulary::train(data, options).save(scratch("c.bin"));
  EXPECT_EQ(file_bytes(scratch("a.bin")), file_bytes(scratch("b.bin")));
  EXPECT_NE(file_bytes(scratch("a.bin")), file_bytes(scratch("c.bin")));
}

TEST(Vocabulary, TransformGivesNormalizedSortedWordsAndADirectIndexOfAllFeatures) {
  const Vocabulary& v = tiny_vocabulary();
  const cv::Mat& d = query_descriptors();
  ASSERT_GT(d.rows, 500);
  BowVector bow;
  FeatureVector features;
  v.transform(d, bow, features, 1);
  ASSERT_FALSE(bow.empty());
  double sum = 0.0;
  for (std::size_t i = 0; i < bow.size(); ++i) {
    if (i > 0) {
      EXPECT_LT(bow[i - 1].first, bow[i].first);
    }
    EXPECT_GT(bow[i].second, 0.0);
    EXPECT_LT(bow[i].first, v.word_count());
    sum += bow[i].second;
  }
  EXPECT_NEAR(sum, 1.0, 1e-12);
  // levels_up 1 in a 3-level tree: nodes at depth 2, at most 64 of them.
  EXPECT_LE(features.size(), 64u);
  std::set<std::uint32_t> seen;
  for (const auto& [node, indices] : features) {
    EXPECT_LT(node, v.node_count());
    for (const std::uint32_t i : indices) EXPECT_TRUE(seen.insert(i).second);
  }
  EXPECT_EQ(seen.size(), static_cast<std::size_t>(d.rows));
  // Features under one node share the node's word prefix: their words lie under it,
  // so two features under different depth-2 nodes never have the same word.
  std::map<std::uint32_t, std::uint32_t> node_of_word;
  for (const auto& [node, indices] : features) {
    for (const std::uint32_t i : indices) {
      const auto word = v.word_of(descriptor_from_row(d, static_cast<int>(i)));
      const auto [it, inserted] = node_of_word.emplace(word, node);
      EXPECT_EQ(it->second, node);
    }
  }
}

TEST(Vocabulary, TransformIsDeterministicAndLevelsUpCoarsensTheDirectIndex) {
  const Vocabulary& v = tiny_vocabulary();
  BowVector a, b;
  FeatureVector fa, fb, coarse;
  v.transform(query_descriptors(), a, fa, 1);
  v.transform(query_descriptors(), b, fb, 1);
  EXPECT_EQ(a, b);
  EXPECT_EQ(fa, fb);
  v.transform(query_descriptors(), b, coarse, 4);  // clamped to depth 1: at most k nodes
  EXPECT_EQ(a, b);
  EXPECT_LE(coarse.size(), 8u);
  EXPECT_LT(coarse.size(), fa.size());
  BowVector plain;
  v.transform(query_descriptors(), plain);
  EXPECT_EQ(plain, a);
}

TEST(Vocabulary, ScoreIsOneForItselfZeroForDisjointAndSymmetric) {
  const Vocabulary& v = tiny_vocabulary();
  BowVector a, b;
  v.transform(query_descriptors(), a);
  v.transform(orb_descriptors(texture_images().at(5), OrbOptions{}), b);
  EXPECT_NEAR(Vocabulary::score(a, a), 1.0, 1e-12);
  const double ab = Vocabulary::score(a, b);
  EXPECT_DOUBLE_EQ(ab, Vocabulary::score(b, a));
  EXPECT_GT(ab, 0.0);
  EXPECT_LT(ab, 0.9);
  // 1 - 0.5 |a - b|_1 computed densely.
  std::vector<double> dense(v.word_count(), 0.0);
  for (const auto& [w, x] : a) dense[w] += x;
  for (const auto& [w, x] : b) dense[w] -= x;
  double l1 = 0.0;
  for (const double x : dense) l1 += std::abs(x);
  EXPECT_NEAR(ab, 1.0 - 0.5 * l1, 1e-12);

  const BowVector p{{1, 0.5}, {3, 0.5}};
  const BowVector q{{2, 0.25}, {4, 0.75}};
  EXPECT_DOUBLE_EQ(Vocabulary::score(p, q), 0.0);
  EXPECT_DOUBLE_EQ(Vocabulary::score(p, {}), 0.0);
  const BowVector r{{1, 0.25}, {2, 0.75}};
  EXPECT_DOUBLE_EQ(Vocabulary::score(p, r), 0.25);
}

TEST(Vocabulary, SaveLoadRoundTripGivesIdenticalTransforms) {
  const Vocabulary& v = tiny_vocabulary();
  const auto path = scratch("tiny.bin");
  v.save(path);
  const Vocabulary loaded = Vocabulary::load(path);
  EXPECT_EQ(loaded.word_count(), v.word_count());
  EXPECT_EQ(loaded.node_count(), v.node_count());
  EXPECT_EQ(loaded.branching(), v.branching());
  EXPECT_EQ(loaded.levels(), v.levels());
  for (std::size_t i = 0; i < texture_images().size(); i += 3) {
    const cv::Mat d = orb_descriptors(texture_images()[i], OrbOptions{});
    BowVector a, b;
    FeatureVector fa, fb;
    v.transform(d, a, fa, 1);
    loaded.transform(d, b, fb, 1);
    EXPECT_EQ(a, b);
    EXPECT_EQ(fa, fb);
  }
  loaded.save(scratch("tiny_again.bin"));
  EXPECT_EQ(file_bytes(path), file_bytes(scratch("tiny_again.bin")));
}

void expect_input_error_naming(const std::filesystem::path& path, const std::string& problem) {
  try {
    Vocabulary::load(path);
    FAIL() << "loaded a bad file: " << problem;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos);
    EXPECT_NE(std::string(e.what()).find(problem), std::string::npos) << e.what();
  }
}

TEST(Vocabulary, BadFilesAreInputErrorsNamingTheFile) {
  const auto good = scratch("good.bin");
  tiny_vocabulary().save(good);
  const std::vector<char> bytes = file_bytes(good);
  ASSERT_GT(bytes.size(), 1000u);

  expect_input_error_naming(scratch("missing.bin"), "cannot open");
  std::filesystem::create_directories(scratch("folder.bin"));
  expect_input_error_naming(scratch("folder.bin"), "is a folder");  // was std::bad_alloc

  std::vector<char> truncated(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(bytes.size() / 2));
  write_bytes(scratch("truncated.bin"), truncated);
  expect_input_error_naming(scratch("truncated.bin"), "truncated");

  write_bytes(scratch("short.bin"), std::vector<char>(bytes.begin(), bytes.begin() + 10));
  expect_input_error_naming(scratch("short.bin"), "shorter than the header");

  std::vector<char> magic = bytes;
  magic[0] = 'X';
  write_bytes(scratch("magic.bin"), magic);
  expect_input_error_naming(scratch("magic.bin"), "wrong magic");

  std::vector<char> version = bytes;
  version[8] = 9;
  write_bytes(scratch("version.bin"), version);
  expect_input_error_naming(scratch("version.bin"), "version 9");

  std::vector<char> flipped = bytes;
  flipped[bytes.size() / 2] = static_cast<char>(flipped[bytes.size() / 2] ^ 0x10);
  write_bytes(scratch("flipped.bin"), flipped);
  expect_input_error_naming(scratch("flipped.bin"), "checksum");
}

// The file's checksum (FNV-1a over 64-bit words, see vocabulary_file.cpp), to forge
// files that pass it but are inconsistent.
void rewrite_checksum(std::vector<char>& bytes) {
  std::uint64_t hash = 0xcbf29ce484222325ull;
  const std::size_t end = bytes.size() - 8;
  for (std::size_t offset = 0; offset < end; offset += 8) {
    std::uint64_t word = 0;
    std::memcpy(&word, bytes.data() + offset, 8);
    hash = (hash ^ word) * 0x100000001b3ull;
  }
  std::memcpy(bytes.data() + end, &hash, 8);
}

TEST(Vocabulary, ConsistentChecksumButBrokenTreeIsAnInputError) {
  const auto good = scratch("good2.bin");
  tiny_vocabulary().save(good);
  const std::vector<char> bytes = file_bytes(good);
  std::vector<char> forged = bytes;
  rewrite_checksum(forged);
  ASSERT_EQ(forged, bytes);  // the test's checksum is the file's

  forged[32] = 0;  // root without children
  rewrite_checksum(forged);
  write_bytes(scratch("rootleaf.bin"), forged);
  expect_input_error_naming(scratch("rootleaf.bin"), "do not describe a tree");

  forged = bytes;
  forged[33] = 9;  // first child of the root claims 9 children (k is 8)
  rewrite_checksum(forged);
  write_bytes(scratch("wide.bin"), forged);
  expect_input_error_naming(scratch("wide.bin"), "do not describe a tree");

  forged = bytes;
  forged[12] = 1;  // k = 1
  rewrite_checksum(forged);
  write_bytes(scratch("k1.bin"), forged);
  expect_input_error_naming(scratch("k1.bin"), "invalid vocabulary header");

  forged = bytes;
  const double negative = -1.0;
  std::memcpy(forged.data() + forged.size() - 16, &negative, 8);  // last word's weight
  rewrite_checksum(forged);
  write_bytes(scratch("weight.bin"), forged);
  expect_input_error_naming(scratch("weight.bin"), "invalid word weight");
}

TEST(Vocabulary, RejectsBadOptionsEmptyDataAndWrongDescriptors) {
  TrainOptions options;
  options.k = 1;
  EXPECT_THROW(options.validate(), ConfigError);
  options = TrainOptions{};
  options.levels = 0;
  EXPECT_THROW(Vocabulary::train(training_descriptors({0}, 0, 1), options), ConfigError);
  EXPECT_THROW(Vocabulary::train({cv::Mat(), cv::Mat()}, TrainOptions{}), DegenerateInputError);
  EXPECT_THROW(Vocabulary::train({cv::Mat(3, 16, CV_8UC1)}, TrainOptions{}), Error);

  BowVector bow;
  FeatureVector features;
  EXPECT_THROW(tiny_vocabulary().transform(cv::Mat(3, 32, CV_32FC1), bow, features), Error);
  EXPECT_THROW(tiny_vocabulary().transform(query_descriptors(), bow, features, -1), ConfigError);
  EXPECT_THROW(Vocabulary().transform(query_descriptors(), bow, features), Error);
  tiny_vocabulary().transform(cv::Mat(), bow, features);
  EXPECT_TRUE(bow.empty());
  EXPECT_TRUE(features.empty());
}

TEST(Vocabulary, SmallTrainingSetsGiveShallowLeaves) {
  // 3 images x 4 random descriptors, k 10: k-means splits the 12 at the root, and
  // a node with at most k members gets one child per member (as DBoW2), so every
  // descriptor ends in its own leaf and each word occurs in exactly one image.
  std::mt19937_64 rng(3);
  std::vector<cv::Mat> images;
  for (int i = 0; i < 3; ++i) {
    cv::Mat m(4, 32, CV_8UC1);
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 32; ++c) m.at<std::uint8_t>(r, c) = static_cast<std::uint8_t>(rng());
    }
    images.push_back(m);
  }
  const Vocabulary v = Vocabulary::train(images, TrainOptions{});
  EXPECT_EQ(v.word_count(), 12u);
  for (int i = 0; i < 3; ++i) {
    BowVector bow;
    v.transform(images[static_cast<std::size_t>(i)], bow);
    EXPECT_EQ(bow.size(), 4u);
    for (const auto& [w, x] : bow) {
      EXPECT_NEAR(v.word_weight(w), std::log(3.0), 1e-12);  // each word in one of 3 images
      EXPECT_NEAR(x, 0.25, 1e-12);
    }
  }
}

}  // namespace
}  // namespace orslam::bow
