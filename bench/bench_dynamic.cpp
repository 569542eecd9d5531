// Per-frame cost of dynamic landmark rejection (issue 7: at most 3 ms per frame on one core):
// the epipolar cue on ~1000 matches against the reference frame plus the LC-CRF over ~1000
// landmarks; the epipolar cue on real-Kinect-like noise against OpenCV's classic RANSAC.
// Run: build/bench/bench_dynamic (repetitions report mean/median/stddev).
#include <benchmark/benchmark.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "dynamic/dynamic_labelling.h"
#include "dynamic/lc_crf.h"
#include "dynamic/tests/synthetic_landmarks.h"
#include "dynamic/tests/synthetic_two_views.h"

namespace {

using namespace orslam::dynamic;

synthetic::SyntheticLandmarks landmarks(int n) {
  synthetic::SyntheticOptions options;
  options.people = 2;
  options.landmarks_per_person = n / 20;
  options.static_count = n - options.people * options.landmarks_per_person;
  return synthetic::make_synthetic_landmarks(options, 42);
}

void BM_EpipolarDistances(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const auto views = synthetic::make_two_views(42, n, n / 10, false);
  for (auto _ : state) benchmark::DoNotOptimize(epipolar_distances(views.reference, views.current));
}

// As on real Kinect frames: ~90 pairs against the reference frame, about half of them within
// 1 px of their epipolar line (0.7 px noise). The baseline is OpenCV's classic FM_RANSAC
// with the same threshold, confidence and iteration limit, which epipolar_distances used before.
constexpr int kKinectPairs = 90;
constexpr double kKinectNoisePx = 0.7;

void BM_EpipolarDistancesKinectNoise(benchmark::State& state) {
  const auto views = synthetic::make_two_views(42, kKinectPairs, kKinectPairs / 10, false, kKinectNoisePx);
  for (auto _ : state) benchmark::DoNotOptimize(epipolar_distances(views.reference, views.current));
}

void BM_ClassicRansacFKinectNoise(benchmark::State& state) {
  const auto views = synthetic::make_two_views(42, kKinectPairs, kKinectPairs / 10, false, kKinectNoisePx);
  std::vector<cv::Point2f> reference, current;
  for (std::size_t i = 0; i < views.reference.size(); ++i) {
    reference.emplace_back(static_cast<float>(views.reference[i].x()), static_cast<float>(views.reference[i].y()));
    current.emplace_back(static_cast<float>(views.current[i].x()), static_cast<float>(views.current[i].y()));
  }
  const EpipolarOptions options;
  for (auto _ : state) {
    benchmark::DoNotOptimize(cv::findFundamentalMat(reference, current, cv::FM_RANSAC, options.ransac_threshold_px,
                                                    options.confidence, options.max_iterations));
  }
}

void BM_LabelLandmarks(benchmark::State& state) {
  const auto set = landmarks(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(label_landmarks(set.cues));
}

void BM_LabelLandmarksBruteForce(benchmark::State& state) {
  const auto set = landmarks(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(detail::label_landmarks_brute_force(set.cues));
}

// The whole per-frame work: gamma for every match, then the CRF over the landmarks.
void BM_Frame(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const auto views = synthetic::make_two_views(42, n, n / 10, false);
  auto set = landmarks(n);
  for (auto _ : state) {
    const std::vector<double> gamma = epipolar_distances(views.reference, views.current);
    for (std::size_t i = 0; i < set.cues.size(); ++i) set.cues[i].gamma = i < gamma.size() ? gamma[i] : -1.0;
    benchmark::DoNotOptimize(label_landmarks(set.cues));
  }
}

BENCHMARK(BM_EpipolarDistances)->Arg(1000)->Unit(benchmark::kMillisecond)->Repetitions(10)->ReportAggregatesOnly();
BENCHMARK(BM_EpipolarDistancesKinectNoise)->Unit(benchmark::kMillisecond)->Repetitions(10)->ReportAggregatesOnly();
BENCHMARK(BM_ClassicRansacFKinectNoise)->Unit(benchmark::kMillisecond)->Repetitions(10)->ReportAggregatesOnly();
BENCHMARK(BM_LabelLandmarks)->Arg(500)->Arg(1000)->Arg(1500)->Unit(benchmark::kMillisecond)->Repetitions(10)->ReportAggregatesOnly();
BENCHMARK(BM_LabelLandmarksBruteForce)->Arg(1000)->Unit(benchmark::kMillisecond)->Repetitions(3)->ReportAggregatesOnly();
BENCHMARK(BM_Frame)->Arg(1000)->Arg(1500)->Unit(benchmark::kMillisecond)->Repetitions(10)->ReportAggregatesOnly();

}  // namespace

int main(int argc, char** argv) {
  cv::setNumThreads(0);  // one core: OpenCV runs its loops on the calling thread
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
