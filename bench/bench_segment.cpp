// Segmentation timings on one core (cv::setNumThreads(1)): the default network at
// 256x256 (issue 6 asks for at most 25 ms per frame) and the opening of a mask.
// ORSLAM_SEGMENTER_MODEL overrides the model (default: default_segmenter_model_path()).
#include <cstdlib>

#include <benchmark/benchmark.h>
#include <opencv2/imgproc.hpp>

#include "segmentation/mask_refinement.h"
#include "segmentation/onnx_segmenter.h"
#include "segmentation/segmenter_config.h"

namespace {

orslam::OnnxSegmenterOptions model_options() {
  orslam::OnnxSegmenterOptions options;
  const char* model = std::getenv("ORSLAM_SEGMENTER_MODEL");
  options.model = model ? std::filesystem::path(model) : orslam::default_segmenter_model_path();
  return options;
}

orslam::SegmenterInput frame(cv::Size size) {
  orslam::SegmenterInput input;
  input.ir = cv::Mat(size, CV_16UC1);
  cv::randu(input.ir, 100, 4000);
  cv::GaussianBlur(input.ir, input.ir, cv::Size(0, 0), 8.0);
  input.color_size = size;
  return input;
}

void BM_NetworkForward256(benchmark::State& state) {
  cv::setNumThreads(1);
  orslam::OnnxSegmenter segmenter(model_options());
  const cv::Mat blob = segmenter.make_blob(frame(cv::Size(256, 256)));
  for (auto _ : state) benchmark::DoNotOptimize(segmenter.forward(blob));
}
BENCHMARK(BM_NetworkForward256)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// A whole frame: 640x480 IR -> 256x256 -> network -> argmax -> 640x480 labels.
void BM_SegmentFrame640x480(benchmark::State& state) {
  cv::setNumThreads(1);
  orslam::OnnxSegmenter segmenter(model_options());
  const orslam::SegmenterInput input = frame(cv::Size(640, 480));
  for (auto _ : state) benchmark::DoNotOptimize(segmenter.segment(input));
}
BENCHMARK(BM_SegmentFrame640x480)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_RefineMask640x480(benchmark::State& state) {
  cv::setNumThreads(1);
  cv::Mat labels = cv::Mat::zeros(480, 640, CV_8UC1);
  cv::rectangle(labels, cv::Rect(100, 200, 400, 200), cv::Scalar(1), cv::FILLED);
  cv::ellipse(labels, cv::Point(500, 150), cv::Size(60, 140), 0, 0, 360, cv::Scalar(2), cv::FILLED);
  for (auto _ : state) benchmark::DoNotOptimize(orslam::refine_mask(labels));
}
BENCHMARK(BM_RefineMask640x480)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
