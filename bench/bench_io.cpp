// Reading the simulator's stored PNGs: the checksum over a 640x480 depth image's samples
// (ours against zlib's, in the same process) and the whole decode.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <random>
#include <vector>

#include <opencv2/core.hpp>
#include <zlib.h>

#include "io/adler32.h"
#include "io/images.h"
#include "io/stored_png.h"

namespace {

// A 640x480 16-bit image's rows as a stored PNG holds them (a filter byte per row).
std::vector<unsigned char> depth_rows() {
  std::vector<unsigned char> bytes((640 * 2 + 1) * 480);
  std::mt19937 rng(3);
  for (unsigned char& c : bytes) c = static_cast<unsigned char>(rng());
  return bytes;
}

void BM_Adler32Zlib(benchmark::State& state) {
  const std::vector<unsigned char> bytes = depth_rows();
  for (auto _ : state) benchmark::DoNotOptimize(adler32_z(1, bytes.data(), bytes.size()));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes.size()));
}
BENCHMARK(BM_Adler32Zlib);

void BM_Adler32Ours(benchmark::State& state) {
  const std::vector<unsigned char> bytes = depth_rows();
  for (auto _ : state) benchmark::DoNotOptimize(orslam::adler32(1, bytes));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes.size()));
}
BENCHMARK(BM_Adler32Ours);

void BM_DecodeStoredDepthPng(benchmark::State& state) {
  cv::Mat depth(480, 640, CV_16UC1);
  cv::randu(depth, 500, 4500);
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "orslam_bench_io_depth.png";
  orslam::write_png(file, depth, orslam::PngCompression::none);
  std::vector<unsigned char> bytes;
  orslam::read_file_bytes(file, bytes);
  for (auto _ : state) benchmark::DoNotOptimize(orslam::decode_stored_png(bytes, file));
  std::filesystem::remove(file);
}
BENCHMARK(BM_DecodeStoredDepthPng)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
