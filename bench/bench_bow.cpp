// Place-recognition costs: loading the shipped vocabulary, transforming one
// frame's 1000 ORB descriptors, and querying a database of 1000 keyframes.
#include <benchmark/benchmark.h>

#include <random>

#include "bow/keyframe_database.h"
#include "bow/training_images.h"
#include "bow/vocabulary.h"
#include "io/images.h"

namespace {

using namespace orslam::bow;

const Vocabulary& vocabulary() {
  static const Vocabulary v = Vocabulary::load(ORSLAM_VOCABULARY_FILE);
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
    Vocabulary v = Vocabulary::load(ORSLAM_VOCABULARY_FILE);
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

}  // namespace

BENCHMARK_MAIN();
