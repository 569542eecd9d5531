// orslam run: the whole system on a rig sequence (issue 8) — SLAM, segmentation,
// semantic reconstruction per camera, fusion in the robot-base frame, reprojection,
// and the metrics where ground truth exists.
#include <fmt/format.h>

#include "command.h"
#include "pipeline/pipeline.h"
#include "pipeline/run_summary.h"
#include "report/run_report.h"
#include "segmentation/segmenter_config.h"

namespace orslam::cli {
namespace {

struct RunArgs {
  std::string rig, out, config, calibration, calibrate, board, segmenter, model, labels_dir, dynamic;
  double square = 0.0;
  bool sequential = false, live = false, fuse_during_run = false, quiet = false, json = false, report = false;
};

pipeline::PipelineOptions options_from(const RunArgs& args) {
  pipeline::PipelineOptions options = args.config.empty() ? pipeline::PipelineOptions{}
                                                          : pipeline::read_pipeline_options(args.config);
  if (!args.segmenter.empty()) options.segmenter.kind = parse_segmenter_kind(args.segmenter);
  if (!args.model.empty()) options.segmenter.onnx.model = args.model;
  if (!args.labels_dir.empty()) options.segmenter.labels_dir = args.labels_dir;
  if (!args.dynamic.empty()) options.slam.tracking.dynamic_mode = args.dynamic;
  if (args.sequential) options.sequential = true;
  if (args.live) options.live = true;
  if (args.fuse_during_run) options.fuse_during_run = true;
  // An explicitly given model must exist; only the default model falls back to the labels.
  if (!args.model.empty()) options.segmenter_fallback = false;
  options.validate();
  return options;
}

const CommandRegistration kRun{
    "run", "Semantic SLAM of every camera of a rig sequence, table reconstruction and fusion", [](CLI::App& sub) {
      auto args = std::make_shared<RunArgs>();
      sub.add_option("--rig", args->rig, "rig sequence folder")->required();
      sub.add_option("--out", args->out, "output folder")->required();
      sub.add_option("--config", args->config, "pipeline YAML: the keys to change (orslam config prints them all with their defaults)");
      sub.add_option("--calibration", args->calibration,
                     "X, Y and per-camera poses from this file's calibration: (a rig.yaml from orslam calibrate "
                     "--out) instead of the rig.yaml's");
      CLI::Option* calibrate = sub.add_option(
          "--calibrate", args->calibrate,
          "calibrate X, Y and per-camera poses from this folder's checkerboard captures first (rig.yaml, "
          "calibration/captures.txt: the rig folder itself when it holds them; as orslam calibrate does) and run "
          "with that calibration, written to OUT/calibration.yaml");
      calibrate->excludes("--calibration");
      sub.add_option("--board", args->board,
                     "with --calibrate: inner corners COLSxROWS (default: rig.yaml ground_truth, else 9x6)")
          ->needs(calibrate);
      sub.add_option("--square", args->square,
                     "with --calibrate: square size in metres (default: rig.yaml ground_truth, else 0.025)")
          ->needs(calibrate)
          ->check(cli::positive_number());
      sub.add_option("--segmenter", args->segmenter,
                     "onnx (default; ground-truth labels with a warning when the default model is absent), labels "
                     "or ground-truth")
          ->check(CLI::IsMember({"onnx", "labels", "ground-truth"}));
      sub.add_option("--model", args->model, "ONNX model (default: the shipped models/segmenter.onnx)");
      sub.add_option("--labels-dir", args->labels_dir, "label folder of the labels segmenter");
      sub.add_option("--dynamic", args->dynamic, "dynamic landmark rejection: none|semantic|crf|crf+semantic");
      CLI::Option* sequential =
          sub.add_flag("--sequential", args->sequential, "cameras and stages in order on one thread (deterministic)");
      sequential->excludes(sub.add_flag("--live", args->live,
                                        "hand each frame to tracking at its timestamp, as a live camera would, and fuse "
                                        "the keyframes as they come (timing and latencies as on the robot)"));
      sequential->excludes(sub.add_flag("--fuse-during-run", args->fuse_during_run,
                                        "fuse the keyframes as they come, as --live does, instead of after the cameras: "
                                        "memory for what the fusions still take only (hours of recording; the default for "
                                        "recordings beyond fuse_during_run_beyond_s, 300 s)"));
      sub.add_flag("--json", args->json, "print metrics.json instead of the summary");
      sub.add_flag("--report", args->report, "write OUT/report.html after the run (as orslam report --run OUT does)");
      sub.add_flag("--quiet", args->quiet, "no progress output");
      return [args]() {
        if (args->quiet || args->json) quiet_library_log_on_stderr();  // run.log still gets the libraries' warnings
        pipeline::RunRequest request;
        request.rig = args->rig;
        request.out = args->out;
        request.options = options_from(*args);
        request.calibration = args->calibration;
        if (!args->calibrate.empty()) {
          request.calibrate = pipeline::CalibrationCaptures{args->calibrate, args->board, args->square};
        }
        request.quiet = args->quiet || args->json;
        request.stop_early = stop_early_on_ctrl_c();
        const nlohmann::json metrics = pipeline::run_pipeline(request);
        if (args->json) {
          fmt::print("{}\n", metrics.dump(2));
        } else if (!args->quiet) {
          fmt::print("run: {} -> {}\n{}", args->rig, args->out, pipeline::format_run_summary(metrics));
        }
        if (args->report) {
          const report::ReportResult r = report::write_run_report(args->out, args->rig);
          for (const std::string& note : r.left_out) fmt::print(stderr, "report: left out {}\n", note);
          if (!args->json) fmt::print("report: {}\n", r.html.string());
        }
        return metrics["stopped_early"].get<bool>() ? kStoppedEarlyStatus : 0;
      };
    }};

}  // namespace
}  // namespace orslam::cli
