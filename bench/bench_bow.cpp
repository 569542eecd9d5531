// Place-recognition costs: loading the shipped vocabulary (data/orb_vocabulary.bin), transforming one
// frame's 1000 ORB descriptors, and querying a database of 1000 keyframes.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <random>

#include "bow/keyframe_database.h"
#include "bow/training_images.h"
#include "bow/vocabulary.h"
#include "io/images.h"

namespace {

using namespace orslam::bow;

// The shipped vocabulary, or the file named by ORSLAM_BENCH_VOCABULARY (to compare training options).
std::filesystem::path vocabulary_file() {
  const char* other = std::getenv("ORSLAM_BENCH_VOCABULARY");
  return other != nullptr ? std::filesystem::path(other) : std::filesystem::path(ORSLAM_VOCABULARY_FILE);
}

const Vocabulary& vocabulary() {
  static const Vocabulary v = Vocabulary::load(vocabulary_file());
  return v;
}

// ORB descriptors of the fitted texture photos and 3 augmented views of each (48 views).
const std::vector<cv::Mat>& views() {
  static const std::vector<cv::Mat> out = [] {
    std::vector<cv::Mat> d;
    AugmentOptions augment;
    augment.views = 3;
    const auto paths = list_images(std::filesystem::path(ORSLAM_SHARED_DATA) / "textures");
    for (std::size_t i = 0; i < paths.size(); ++i) {
      for (const cv::Mat& view : augmented_views(orslam::read_gray_image(paths[i]), augment, 77 + i)) {
        const cv::Mat desc = orb_descriptors(view, OrbOptions{});
        if (desc.rows >= 500) d.push_back(desc);
      }
    }
    return d;
  }();
  return out;
}

void BM_VocabularyLoad(benchmark::State& state) {
  for (auto _ : state) {
    Vocabulary v = Vocabulary::load(vocabulary_file());
    benchmark::DoNotOptimize(v);
  }
  state.counters["words"] = static_cast<double>(vocabulary().word_count());
}
BENCHMARK(BM_VocabularyLoad)->Unit(benchmark::kMillisecond);

void BM_Transform1000(benchmark::State& state) {
  const cv::Mat& all = views().front();
  const cv::Mat d = all.rowRange(0, std::min(all.rows, 1000));
  BowVector bow;
  FeatureVector features;
  for (auto _ : state) {
    vocabulary().transform(d, bow, features, 4);
    benchmark::DoNotOptimize(bow.data());
  }
  state.counters["descriptors"] = d.rows;
  state.counters["words"] = static_cast<double>(bow.size());
}
BENCHMARK(BM_Transform1000)->Unit(benchmark::kMicrosecond);

// 1000 keyframes: each a random 70% of one of the 48 views' descriptors, so that
// about 20 keyframes show each place, as along a trajectory that revisits it.
void BM_Query1000Keyframes(benchmark::State& state) {
  std::mt19937_64 rng(3);
  KeyframeDatabase db;
  for (std::uint64_t id = 0; id < 1000; ++id) {
    const cv::Mat& source = views()[id % views().size()];
    cv::Mat subset;
    for (int r = 0; r < source.rows; ++r) {
      if (rng() % 10 < 7) subset.push_back(source.row(r));
    }
    BowVector bow;
    vocabulary().transform(subset, bow);
    db.add(id, bow);
  }
  BowVector query;
  vocabulary().transform(views()[5], query);
  std::size_t candidates = 0;
  for (auto _ : state) {
    const auto result = db.query(query, 10);
    candidates = result.size();
    benchmark::DoNotOptimize(result.data());
  }
  state.counters["keyframes_sharing_words"] = static_cast<double>(db.query_matches(query, 100000).size());
  state.counters["returned"] = static_cast<double>(candidates);
}
BENCHMARK(BM_Query1000Keyframes)->Unit(benchmark::kMicrosecond);

// Discrimination on real frames the vocabulary never saw (TUM, used only as a
// check): mean score of consecutive frames over that of frames 30 apart, and how
// often a frame half-way between keyframes 10 apart finds one of its two
// neighbours first. Timed: transforming every frame.
void BM_TumDiscrimination(benchmark::State& state, const char* sequence) {
  std::vector<cv::Mat> frames;
  for (const auto& path : list_images(std::filesystem::path(ORSLAM_SHARED_DATA) / sequence / "rgb")) {
    frames.push_back(orb_descriptors(orslam::read_gray_image(path), OrbOptions{}));
  }
  std::vector<BowVector> bows(frames.size());
  for (auto _ : state) {
    for (std::size_t i = 0; i < frames.size(); ++i) vocabulary().transform(frames[i], bows[i]);
  }
  double near = 0.0;
  double far = 0.0;
  std::size_t pairs = 0;
  for (std::size_t i = 0; i + 30 < bows.size(); ++i, ++pairs) {
    near += score(bows[i], bows[i + 1]);
    far += score(bows[i], bows[i + 30]);
  }
  KeyframeDatabase db;
  for (std::size_t i = 0; i < bows.size(); i += 10) db.add(i, bows[i]);
  std::size_t queries = 0;
  std::size_t found = 0;
  for (std::size_t q = 5; q < bows.size(); q += 10, ++queries) {
    const auto result = db.query(bows[q], 1);
    if (!result.empty() && (result[0].first == q - 5 || result[0].first == q + 5)) ++found;
  }
  state.counters["frames"] = static_cast<double>(frames.size());
  state.counters["score_near"] = near / static_cast<double>(pairs);
  state.counters["near_over_far"] = near / far;
  state.counters["top1"] = static_cast<double>(found) / static_cast<double>(queries);
}
BENCHMARK_CAPTURE(BM_TumDiscrimination, teddy, "tum_fr3_teddy_head")->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_TumDiscrimination, fr1_xyz, "tum_fr1_xyz_head")->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
