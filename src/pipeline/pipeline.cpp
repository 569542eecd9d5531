#include "pipeline/pipeline.h"

#include <algorithm>
#include <chrono>
#include <exception>
#include <fstream>
#include <limits>
#include <optional>
#include <thread>

#include <fmt/format.h>
#include <opencv2/core/utility.hpp>

#include "core/error.h"
#include "core/heap_reserve.h"
#include "core/progress.h"
#include "core/starvation_watch.h"
#include "core/text_parse.h"
#include "core/thread_priority.h"
#include "io/rig.h"
#include "io/yaml_util.h"
#include "pipeline/calibration_choice.h"
#include "pipeline/camera_stage.h"
#include "pipeline/evaluation.h"
#include "pipeline/fusion_stage.h"
#include "pipeline/live_fusion.h"
#include "pipeline/run_log.h"
#include "pipeline/run_outputs.h"
#include "pipeline/run_warnings.h"
#include "recon/point_cloud.h"

namespace orslam::pipeline {

namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// The default ONNX model, or ground-truth labels with a warning when it is absent.
SegmenterConfig choose_segmenter(const PipelineOptions& options, const RigSequence& sequence, RunLog& log) {
  SegmenterConfig config = options.segmenter;
  if (config.kind == SegmenterKind::onnx && (config.onnx.model.empty() || config.onnx.model == "default")) {
    try {
      config.onnx.model = default_segmenter_model_path();
    } catch (const ConfigError& e) {
      if (!options.segmenter_fallback) throw;
      const bool labels = std::all_of(sequence.streams.begin(), sequence.streams.end(), [](const RigCameraStream& s) {
        return !s.frames.empty() && !s.frames.front().labels.empty();
      });
      if (!labels) throw;
      log.warn(fmt::format("no default segmentation model ({}); segmenting with the ground-truth labels", e.what()));
      config.kind = SegmenterKind::ground_truth;
    }
  }
  return config;
}

// A threaded run of a long recording fuses during the run (PipelineOptions::
// fuse_during_run_beyond_s): the replay would keep every keyframe's cloud and view.
void fuse_long_recording_during_run(PipelineOptions& options, const RigSequence& sequence, RunLog& log) {
  double longest_s = 0.0;
  for (const RigCameraStream& s : sequence.streams) {
    longest_s = std::max(longest_s, s.frames.back().timestamp - s.frames.front().timestamp);
  }
  if (options.sequential && options.long_recording(longest_s)) {
    log.warn(fmt::format("the recording spans {:.0f} s; sequential, the run keeps every keyframe's cloud and view for "
                         "the fusions after the cameras (about 100 MB a minute of two 640x480 cameras)",
                         longest_s));
  }
  if (options.fuses_during_run() || !options.fuses_during_run(longest_s)) return;
  options.fuse_during_run = true;
  log.info(fmt::format("the recording spans {:.0f} s, more than fuse_during_run_beyond_s = {:g} s: fusing the "
                       "keyframes as they come, keeping only what the fusions still take",
                       longest_s, options.fuse_during_run_beyond_s));
}

// The run after its log is open (run_pipeline records in the log why a run stopped).
json run_logged(const RunRequest& request, PipelineOptions options, RunLog& log, Clock::time_point total_start) {
  RigSequence sequence = open_rig_sequence(request.rig);  // cut to the frames read when stopped early
  if (sequence.streams.empty()) throw InputError(request.rig / "rig.yaml", "the rig has no cameras");
  for (const RigCameraStream& s : sequence.streams) {
    if (s.frames.empty()) throw InputError(rig_camera_dir(request.rig, s.camera.name), "the camera has no frames");
    check_first_frame(s);
  }
  warn_of_depth_scales(sequence, log);
  std::filesystem::path calibration_file = request.calibration;
  json calibrated_from;
  double calibration_s = 0.0;
  if (request.calibrate) {
    const auto calibration_start = Clock::now();
    calibration_file = calibrate_from_captures(*request.calibrate, sequence.config.cameras, request.out, log, calibrated_from);
    calibration_s = seconds_since(calibration_start);
  }
  json calibration_report = json::object();
  const RigExtrinsics calibration = choose_calibration(sequence.config, calibration_file, log, calibration_report);
  options.segmenter = choose_segmenter(options, sequence, log);
  std::vector<std::unique_ptr<Segmenter>> segmenters;
  for (const RigCameraStream& s : sequence.streams) {
    // A labels folder with one subfolder per camera serves the whole rig.
    SegmenterConfig config = options.segmenter;
    if (config.kind == SegmenterKind::labels && std::filesystem::is_directory(config.labels_dir / s.camera.name)) {
      config.labels_dir /= s.camera.name;
    }
    segmenters.push_back(make_segmenter(config));
    check_segmenter_inputs(*segmenters.back(), s);
  }
  warn_of_kinematics_gaps(sequence, log);
  fuse_long_recording_during_run(options, sequence, log);
  std::vector<std::string> camera_names;
  for (const RigCameraStream& s : sequence.streams) camera_names.push_back(s.camera.name);
  remove_earlier_run_outputs(request.out, camera_names);
  save_yaml_file(request.out / "config.yaml", pipeline_options_to_yaml(options));
  const std::string mode = options.sequential ? "sequential" : options.live ? "live" : "threaded";
  log.info(fmt::format("{}: {} cameras, segmenter {}, {} mode{}", request.rig.string(), sequence.streams.size(),
                       segmenters.front()->name(), mode,
                       options.fuse_during_run && !options.live ? ", fusing the keyframes as they come" : ""));

  // Per camera: SLAM, segmentation at keyframes, semantic map; one thread each.
  // The cameras' threads already fill the cores; OpenCV's own worker threads (network,
  // FAST, resizing) would only add switching: 0.2-1.1 s of the demo's ~9 s.
  // Memory once touched stays resident for the threads' next allocations (the keyframe
  // workers' heap reserves rely on it; core/heap_reserve.h).
  if (!options.sequential && options.keyframe_worker_heap_mb > 0) keep_freed_heap_memory();
  const int opencv_threads = cv::getNumThreads();
  if (!options.sequential) cv::setNumThreads(1);
  const auto pipeline_start = Clock::now();
  const CpuTimes cpu_at_start = read_cpu_times();
  std::optional<LiveClock> live;
  if (options.live) {
    live.emplace(LiveClock{pipeline_start, sequence.streams.front().frames.front().timestamp});
    for (const RigCameraStream& s : sequence.streams) {
      live->first_timestamp = std::min(live->first_timestamp, s.frames.front().timestamp);
    }
  }
  // Live (or fuse_during_run), the fusion follows the keyframes as the cameras make them.
  // Each table it fuses goes to OUT/tables.jsonl at once, one JSON object a line, for
  // whatever follows the run (a robot's planner tailing the file).
  std::ofstream tables_stream;  // before the fusion: it outlives the fusion's thread
  std::optional<LiveFusion> live_fusion;
  if (options.fuses_during_run()) {
    tables_stream.open(request.out / "tables.jsonl");
    if (!tables_stream) throw InputError(request.out / "tables.jsonl", "cannot be written");
    live_fusion.emplace(sequence, calibration, options, live ? &*live : nullptr, [&](const FusionStep& step) {
      if (!step.table) return;
      json line = table_json(*step.table);
      line["timestamp"] = step.timestamp;
      line["keyframe_of"] = step.camera;
      if (step.latency_ms) line["latency_ms"] = *step.latency_ms;
      tables_stream << line.dump() << std::endl;  // flushed: readers see whole lines
    });
  }
  std::size_t total_frames = 0;
  for (const RigCameraStream& s : sequence.streams) total_frames += s.frames.size();
  std::vector<CameraResult> cameras(sequence.streams.size());
  {
    Progress progress("run", total_frames, request.quiet);
    const auto step = [&] { progress.step(); };
    std::vector<std::exception_ptr> errors(cameras.size());
    auto work = [&](std::size_t c) {
      try {
        cameras[c] = run_camera(sequence.streams[c], options, *segmenters[c], step, live ? &*live : nullptr,
                                live_fusion ? &live_fusion->camera(c) : nullptr, request.stop_early);
      } catch (...) {
        errors[c] = std::current_exception();
      }
    };
    if (options.sequential) {
      for (std::size_t c = 0; c < cameras.size(); ++c) work(c);
    } else {
      // The lowered threads yield to every other program (background_priority): say so
      // when that stalls the run, rather than leave it silent for minutes.
      std::optional<StarvationWatch> watch;
      if (options.background_priority != ThreadPriority{}) {
        watch.emplace([&](double cores) {
          log.warn(fmt::format("other programs keep the cores busy: this run got {:.2f} of a core over the last few "
                               "seconds, since its {} threads yield to them (background_priority: {}); "
                               "background_priority: 0 shares the cores with them instead",
                               cores, options.live ? "mapping" : "tracking and mapping",
                               options.background_priority.to_string()));
        });
      }
      std::vector<std::thread> threads;
      for (std::size_t c = 0; c < cameras.size(); ++c) threads.emplace_back(work, c);
      for (std::thread& t : threads) t.join();
    }
    for (const auto& e : errors) {
      if (e) std::rethrow_exception(e);
    }
    progress.finish();
  }
  const double cameras_s = seconds_since(pipeline_start);
  cv::setNumThreads(opencv_threads);
  for (const CameraResult& c : cameras) {
    log.info(fmt::format("{}: {} of {} frames tracked, {} keyframes, table cloud {} points (slam {:.2f} s, recon {:.2f} s)",
                         c.name, c.slam_stats.tracked, c.slam_stats.frames, c.keyframes.size(), c.table.size(),
                         c.slam_s, c.recon_s));
    if (c.table.empty()) log.warn(c.name + ": no table points were reconstructed");
  }

  // Fusion in the robot-base frame.
  const auto fusion_start = Clock::now();
  std::optional<std::vector<FusionStep>> fused_live;
  if (live_fusion) fused_live = live_fusion->finish();
  const FusedMap fused = run_fusion(sequence, calibration, cameras, options, fused_live ? &*fused_live : nullptr);
  const double fusion_s = seconds_since(fusion_start);
  log.info(fmt::format("fusion: {} points in the base frame at t = {:.3f} ({} outliers removed)",
                       fused.fusion.points.size(), fused.timestamp, fused.fusion.outliers_removed));
  if (!fused.table && !fused.fusion.points.empty()) {
    log.warn(fmt::format("no table pose at t = {:.3f}: {}", fused.timestamp, fused.no_table));
  }
  warn_of_calibration_errors(fused.fusion, log);
  for (std::size_t c = 0; c < cameras.size(); ++c) {
    if (fused.global_from_world[c] || cameras[c].table.empty()) continue;
    log.warn(fmt::format("{}: no place in the robot-base frame at t = {:.3f} ({}): its fused masks are its SLAM masks",
                         cameras[c].name, fused.timestamp, unplaced_reason(sequence, calibration, c, fused.timestamp)));
  }

  // Stopped early: what follows takes each camera's frames up to where it stopped (the
  // fusions above are done, so none of them reads the frames any more).
  bool stopped_early = false;
  for (std::size_t c = 0; c < cameras.size(); ++c) {
    std::vector<RgbdFrame>& frames = sequence.streams[c].frames;
    if (cameras[c].frames_read == frames.size()) continue;
    stopped_early = true;
    log.warn(fmt::format("{}: stopped early after {} of {} frames{}: the masks and the evaluation take those", cameras[c].name,
                         cameras[c].frames_read, frames.size(),
                         cameras[c].frames_read > 0
                             ? fmt::format(" (the last at t = {:.3f})", frames[cameras[c].frames_read - 1].timestamp)
                             : ""));
    frames.resize(cameras[c].frames_read);
  }

  // Reprojection of each camera's cloud and of the fused cloud into the evaluated frames.
  const auto reprojection_start = Clock::now();
  std::vector<std::vector<FrameMasks>> masks(cameras.size());
  {
    const auto stride = static_cast<std::size_t>(options.evaluation.dice_stride);
    std::size_t evaluated_frames = 0;
    for (const RigCameraStream& s : sequence.streams) evaluated_frames += (s.frames.size() + stride - 1) / stride;
    Progress progress("reproject", evaluated_frames, request.quiet);
    const auto step = [&] { progress.step(); };
    auto work = [&](std::size_t c) {
      std::optional<recon::Points> fused_world;
      if (fused.global_from_world[c]) fused_world = recon::transform_points(fused.global_from_world[c]->inverse(), fused.fusion.points);
      const RigPose rig_pose = [&, c](double t) { return world_from_camera_by_rig(sequence, calibration, cameras, fused, c, t); };
      masks[c] = reproject_camera(sequence.streams[c], cameras[c], fused_world ? &*fused_world : nullptr, options, rig_pose,
                                  step);
    };
    if (options.sequential) {
      for (std::size_t c = 0; c < cameras.size(); ++c) work(c);
    } else {
      std::vector<std::thread> threads;
      for (std::size_t c = 0; c < cameras.size(); ++c) threads.emplace_back(work, c);
      for (std::thread& t : threads) t.join();
    }
  }
  const double reprojection_s = seconds_since(reprojection_start);
  const double pipeline_s = seconds_since(pipeline_start);
  const CpuTimes cpu_at_end = read_cpu_times();

  // Outputs and evaluation.
  json metrics = write_run_outputs(request.out, {sequence, cameras, fused, masks}, segmenters, options,
                                   {cameras_s, fusion_s, reprojection_s, pipeline_s}, log);
  // Absolute: `orslam report` reads the sequence from wherever it runs.
  metrics["sequence"] = std::filesystem::absolute(request.rig).lexically_normal().string();
  metrics["segmenter"] = segmenters.front()->name();
  metrics["mode"] = mode;
  metrics["stopped_early"] = stopped_early;
  metrics["dynamic_mode"] = options.slam.tracking.dynamic_mode;
  metrics["calibration"] = calibration_report;
  if (request.calibrate) {
    metrics["calibrated_from"] = calibrated_from;
    metrics["timing"]["calibration_s"] = calibration_s;
  }
  metrics["timing"]["total_s"] = seconds_since(total_start);
  // The span of the frames the cameras read, all cameras together: pipeline_s below it is
  // faster than real time.
  double first = std::numeric_limits<double>::infinity(), last = -first;
  for (const RigCameraStream& s : sequence.streams) {
    if (s.frames.empty()) continue;
    first = std::min(first, s.frames.front().timestamp);
    last = std::max(last, s.frames.back().timestamp);
  }
  metrics["timing"]["recording_s"] = last >= first ? last - first : 0.0;
  // CPU seconds during the pipeline: this run's, and other programs' (a busy machine
  // makes pipeline_s and the stage medians no measure of orslam alone).
  metrics["timing"]["pipeline_cpu_s"] = cpu_at_end.process_s - cpu_at_start.process_s;
  if (cpu_at_end.machine_total_s > 0.0) {
    metrics["timing"]["other_programs_cpu_s"] = std::max(0.0, (cpu_at_end.machine_busy_s - cpu_at_start.machine_busy_s) -
                                                                  (cpu_at_end.process_s - cpu_at_start.process_s));
  }
  write_text_file(request.out / "metrics.json", metrics.dump(2) + "\n");
  log.info(fmt::format("done: pipeline {:.2f} s, total {:.2f} s -> {}", pipeline_s, seconds_since(total_start),
                       request.out.string()));
  return metrics;
}

}  // namespace

json run_pipeline(const RunRequest& request) {
  const auto total_start = Clock::now();
  request.options.validate();
  if (request.calibrate && !request.calibration.empty()) {
    throw ConfigError("a run takes either a calibration file or captures to calibrate from, not both");
  }
  std::filesystem::create_directories(request.out);
  RunLog log(request.out / "run.log", request.quiet);
  const LibraryLogCapture library_log(log);
  try {
    return run_logged(request, request.options, log, total_start);
  } catch (const std::exception& e) {
    log.record("error", e.what());  // the file only: the caller reports it
    throw;
  }
}

}  // namespace orslam::pipeline
