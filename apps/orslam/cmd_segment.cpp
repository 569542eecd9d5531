// orslam segment: run a segmenter over one camera of a rig sequence, refine the
// masks by opening, write raw and refined label PNGs, report time per frame and,
// where the sequence has ground-truth labels, per-class DICE.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <numeric>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "command.h"
#include "core/text_parse.h"
#include "io/rig.h"
#include "io/yaml_util.h"
#include "segmentation/segment_sequence.h"
#include "segmentation/segmenter_config.h"

namespace orslam::cli {
namespace {

struct SegmentArgs {
  std::string rig;
  std::string camera;
  std::string segmenter;
  std::string model;
  std::string labels_dir;
  std::string config;
  std::string out;
  int radius = -1;
  int threads = 0;
  bool quiet = false;
};

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const std::size_t mid = values.size() / 2;
  return values.size() % 2 ? values[mid] : 0.5 * (values[mid - 1] + values[mid]);
}

nlohmann::json dice_json(const std::map<int, std::vector<FrameDice>>& dice, const std::map<int, std::string>& classes) {
  nlohmann::json result = nlohmann::json::object();
  for (const auto& [id, per_frame] : dice) {
    const DiceSummary summary = summarize_dice(per_frame);
    if (summary.frames > 0) {
      result[classes.at(id)] = {{"mean", summary.mean}, {"median", summary.median}, {"frames", summary.frames}};
    }
  }
  return result;
}

int run_segment(const SegmentArgs& args) {
  SegmenterConfig config = args.config.empty() ? SegmenterConfig{} : read_segmenter_config(args.config);
  if (!args.segmenter.empty()) config.kind = parse_segmenter_kind(args.segmenter);
  if (!args.model.empty()) config.onnx.model = args.model;
  if (!args.labels_dir.empty()) config.labels_dir = args.labels_dir;
  if (args.radius >= 0) config.refinement.disc_radius_px = args.radius;
  if (config.kind == SegmenterKind::onnx && config.onnx.model.empty()) {
    config.onnx.model = default_segmenter_model_path();
  }
  config.validate();
  if (args.threads > 0) cv::setNumThreads(args.threads);

  const RigSequence sequence = open_rig_sequence(args.rig);
  const RigCameraStream& stream = sequence.stream(args.camera);
  check_first_frame(stream);
  const auto segmenter = make_segmenter(config);
  const std::filesystem::path out = args.out;
  std::filesystem::create_directories(out);
  save_yaml_file(out / "segmenter.yaml", segmenter_config_to_yaml(config));

  const SegmentSequenceResult result =
      segment_sequence(stream, *segmenter, config.refinement, sequence.config.classes, out, args.quiet);
  for (const auto& message : result.skipped) fmt::print(stderr, "orslam: skipped {}\n", message);

  const double total_ms = std::accumulate(result.segment_ms.begin(), result.segment_ms.end(), 0.0);
  const double mean_ms = result.segment_ms.empty() ? 0.0 : total_ms / static_cast<double>(result.segment_ms.size());
  fmt::print("segmenter {} on {} / {}: {} frames, {} skipped\n", segmenter->name(), args.rig, args.camera,
             result.segment_ms.size(), result.skipped.size());
  fmt::print("time per frame: median {:.2f} ms, mean {:.2f} ms (wall); median {:.2f} ms CPU\n",
             median(result.segment_ms), mean_ms, median(result.segment_cpu_ms));
  nlohmann::json metrics = {{"segmenter", segmenter->name()},
                            {"camera", args.camera},
                            {"frames", result.segment_ms.size()},
                            {"skipped", result.skipped.size()},
                            {"segment_ms_median", median(result.segment_ms)},
                            {"segment_ms_mean", mean_ms},
                            {"segment_cpu_ms_median", median(result.segment_cpu_ms)}};
  if (result.frames_with_ground_truth > 0) {
    // Mean over frames where the class is in the prediction or the truth (orslam eval dice).
    fmt::print("DICE (mean over frames) of {} frames with ground truth:\n", result.frames_with_ground_truth);
    fmt::print("  {:<20} {:>8} {:>8} {:>7}\n", "class", "raw", "refined", "frames");
    for (const auto& [id, name] : sequence.config.classes) {
      if (id == kBackground) continue;
      const DiceSummary raw = summarize_dice(result.dice_raw.at(id));
      const DiceSummary refined = summarize_dice(result.dice_refined.at(id));
      if (raw.frames == 0 && refined.frames == 0) continue;
      fmt::print("  {:<20} {:>8.4f} {:>8.4f} {:>7}\n", name, raw.mean, refined.mean, raw.frames);
    }
    metrics["frames_with_ground_truth"] = result.frames_with_ground_truth;
    metrics["dice_raw"] = dice_json(result.dice_raw, sequence.config.classes);
    metrics["dice_refined"] = dice_json(result.dice_refined, sequence.config.classes);
  }
  write_text_file(out / "metrics.json", metrics.dump(2) + "\n");
  return result.segment_ms.empty() ? 2 : 0;
}

const CommandRegistration kSegment{
    "segment", "Segment a camera's images (ONNX network, label files or ground truth) and refine the masks",
    [](CLI::App& sub) {
      auto args = std::make_shared<SegmentArgs>();
      sub.add_option("--rig", args->rig, "rig sequence folder")->required();
      sub.add_option("--camera", args->camera, "camera name in rig.yaml")->required();
      sub.add_option("--segmenter", args->segmenter, "onnx (default), labels or ground-truth")
          ->check(CLI::IsMember({"onnx", "labels", "ground-truth"}));
      sub.add_option("--model", args->model, "ONNX model (default: the shipped models/segmenter.onnx)");
      sub.add_option("--dir", args->labels_dir, "label folder of the labels segmenter (<timestamp>.png)");
      sub.add_option("--config", args->config, "segmenter YAML: the keys of orslam config's segmenter: section to change");
      sub.add_option("--radius", args->radius, "opening disc radius in px (default 10; 0 = no refinement)")
          ->check(cli::non_negative_number());
      sub.add_option("--threads", args->threads, "OpenCV threads (default: OpenCV's choice)")->check(cli::positive_number());
      sub.add_option("--out", args->out, "output folder (raw/, refined/, metrics.json)")->required();
      sub.add_flag("--quiet", args->quiet, "no progress output");
      return [args] { return run_segment(*args); };
    }};

}  // namespace
}  // namespace orslam::cli
