// Tracking time per frame at 640 x 480, sequential mode (feature extraction + tracking
// + keyframe decision; local mapping runs in between but is not timed), on the shared
// tum_fr3_teddy_head frames. Reports wall-clock and this thread's CPU time (the latter
// is what one core spends, robust to a loaded machine): median, p95 as counters.
#include <algorithm>
#include <filesystem>
#include <vector>

#include <benchmark/benchmark.h>
#include <opencv2/imgproc.hpp>

#include "io/images.h"
#include "io/tum_sequence.h"
#include "slam/system.h"

namespace {

using namespace orslam;

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

void BM_TrackingSequential(benchmark::State& state) {
  const std::filesystem::path dir = std::filesystem::path(ORSLAM_SHARED_DATA) / "tum_fr3_teddy_head";
  const CameraIntrinsics intrinsics = tum_intrinsics_preset("fr3");
  const TumSequence seq = open_tum_sequence(dir, intrinsics);
  const std::size_t n = std::min<std::size_t>(static_cast<std::size_t>(state.range(0)), seq.frames.size());
  std::vector<slam::FrameInput> inputs;
  for (std::size_t i = 0; i < n; ++i) {
    slam::FrameInput in;
    in.index = i;
    in.timestamp = seq.frames[i].timestamp;
    cv::cvtColor(read_color_image(seq.frames[i].rgb), in.gray, cv::COLOR_BGR2GRAY);
    in.depth = read_depth_image(seq.frames[i].depth);
    inputs.push_back(in);
  }
  std::vector<double> wall, cpu;
  for (auto _ : state) {
    slam::SlamOptions options;
    options.sequential = true;
    slam::System system(options, intrinsics);
    for (const auto& in : inputs) {
      const slam::FrameRecord& r = system.process(in);
      // process() also maps new keyframes in sequential mode: time only the tracking part.
      wall.push_back(r.tracking_ms);
      cpu.push_back(r.tracking_ms_cpu);
    }
    system.finish();
  }
  state.counters["wall_median_ms"] = percentile(wall, 0.5);
  state.counters["wall_p95_ms"] = percentile(wall, 0.95);
  state.counters["cpu_median_ms"] = percentile(cpu, 0.5);
  state.counters["cpu_p95_ms"] = percentile(cpu, 0.95);
}
BENCHMARK(BM_TrackingSequential)->Arg(200)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
