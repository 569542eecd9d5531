#include "pipeline/pipeline.h"

#include <algorithm>
#include <chrono>
#include <exception>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <thread>

#include <fmt/format.h>
#include <opencv2/core/utility.hpp>

#include "core/error.h"
#include "core/heap_reserve.h"
#include "core/percentile.h"
#include "core/progress.h"
#include "eval/ate.h"
#include "eval/eval_json.h"
#include "eval/rpe.h"
#include "eval/statistics.h"
#include "fusion/rig_frames.h"
#include "io/ply.h"
#include "io/rig.h"
#include "io/yaml_util.h"
#include "pipeline/calibration_choice.h"
#include "pipeline/camera_stage.h"
#include "pipeline/evaluation.h"
#include "pipeline/fusion_stage.h"
#include "pipeline/run_log.h"
#include "recon/point_cloud.h"

namespace orslam::pipeline {

namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

double median_of(std::vector<double> values) { return values.empty() ? 0.0 : compute_statistics(std::move(values)).median; }

json pose_json(const Pose& pose) {
  const auto tq = pose_to_tq(pose);
  return json(std::vector<double>(tq.begin(), tq.end()));
}

json vector_json(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

json table_json(const fusion::TableGeometry& t) {
  return {{"plane", {{"normal", vector_json(t.normal)}, {"offset", t.offset}, {"inliers", t.plane_inliers},
                     {"rmse", t.plane_rmse}}},
          {"box", {{"centre", vector_json(t.box_centre_base)}, {"size", vector_json(t.size)}}},
          {"pose", pose_json(t.base_from_table)}};
}

// Why the fusion could not put camera c in the robot-base frame at time t.
std::string unplaced_reason(const RigSequence& sequence, const RigExtrinsics& calibration, std::size_t c, double t) {
  const RigCamera& camera = sequence.streams[c].camera;
  std::string why;
  if (!camera_on_mount(calibration, sequence.config.cameras, camera, &why)) return why;
  if (camera.mount == Mount::op) {
    if (sequence.kinematics.empty()) return "the rig has no kinematics.txt";
    try {
      fusion::op_from_base_at(sequence.kinematics, t);
    } catch (const DegenerateInputError& e) {
      // Often a clock apart from the cameras' (kinematics stamped on another machine).
      return fmt::format("kinematics.txt: {}", e.what());
    }
  }
  return "no tracked pose near that time";
}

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

// The run after its log is open (run_pipeline records in the log why a run stopped).
json run_logged(const RunRequest& request, PipelineOptions options, RunLog& log, Clock::time_point total_start) {
  const RigSequence sequence = open_rig_sequence(request.rig);
  if (sequence.streams.empty()) throw InputError(request.rig / "rig.yaml", "the rig has no cameras");
  for (const RigCameraStream& s : sequence.streams) {
    if (s.frames.empty()) throw InputError(rig_camera_dir(request.rig, s.camera.name), "the camera has no frames");
    check_first_frame(s);
  }
  json calibration_report = json::object();
  const RigExtrinsics calibration = choose_calibration(sequence.config, request.calibration, log, calibration_report);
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
  save_yaml_file(request.out / "config.yaml", pipeline_options_to_yaml(options));
  const std::string mode = options.sequential ? "sequential" : options.live ? "live" : "threaded";
  log.info(fmt::format("{}: {} cameras, segmenter {}, {} mode", request.rig.string(), sequence.streams.size(),
                       segmenters.front()->name(), mode));

  // Per camera: SLAM, segmentation at keyframes, semantic map; one thread each.
  // The cameras' threads already fill the cores; OpenCV's own worker threads (network,
  // FAST, resizing) would only add switching: 0.2-1.1 s of the demo's ~9 s.
  // Memory once touched stays resident for the threads' next allocations (the keyframe
  // workers' heap reserves rely on it; core/heap_reserve.h).
  if (!options.sequential && options.keyframe_worker_heap_mb > 0) keep_freed_heap_memory();
  const int opencv_threads = cv::getNumThreads();
  if (!options.sequential) cv::setNumThreads(1);
  const auto pipeline_start = Clock::now();
  std::optional<LiveClock> live;
  if (options.live) {
    live.emplace(LiveClock{pipeline_start, sequence.streams.front().frames.front().timestamp});
    for (const RigCameraStream& s : sequence.streams) {
      live->first_timestamp = std::min(live->first_timestamp, s.frames.front().timestamp);
    }
  }
  std::size_t total_frames = 0;
  for (const RigCameraStream& s : sequence.streams) total_frames += s.frames.size();
  std::vector<CameraResult> cameras(sequence.streams.size());
  {
    Progress progress("run", total_frames, request.quiet);
    std::mutex progress_mutex;
    const auto step = [&] {
      std::lock_guard lock(progress_mutex);
      progress.step();
    };
    std::vector<std::exception_ptr> errors(cameras.size());
    auto work = [&](std::size_t c) {
      try {
        cameras[c] = run_camera(sequence.streams[c], options, *segmenters[c], step, live ? &*live : nullptr);
      } catch (...) {
        errors[c] = std::current_exception();
      }
    };
    if (options.sequential) {
      for (std::size_t c = 0; c < cameras.size(); ++c) work(c);
    } else {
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
  const FusedMap fused = run_fusion(sequence, calibration, cameras, options);
  const double fusion_s = seconds_since(fusion_start);
  log.info(fmt::format("fusion: {} points in the base frame at t = {:.3f} ({} outliers removed)",
                       fused.fusion.points.size(), fused.timestamp, fused.fusion.outliers_removed));
  for (std::size_t c = 0; c < cameras.size(); ++c) {
    if (fused.global_from_world[c] || cameras[c].table.empty()) continue;
    log.warn(fmt::format("{}: no place in the robot-base frame at t = {:.3f} ({}): its fused masks are its SLAM masks",
                         cameras[c].name, fused.timestamp, unplaced_reason(sequence, calibration, c, fused.timestamp)));
  }

  // Reprojection of each camera's cloud and of the fused cloud into the evaluated frames.
  const auto reprojection_start = Clock::now();
  std::vector<std::vector<FrameMasks>> masks(cameras.size());
  {
    auto work = [&](std::size_t c) {
      std::optional<recon::Points> fused_world;
      if (fused.global_from_world[c]) fused_world = recon::transform_points(fused.global_from_world[c]->inverse(), fused.fusion.points);
      const RigPose rig_pose = [&, c](double t) { return world_from_camera_by_rig(sequence, calibration, cameras, fused, c, t); };
      masks[c] = reproject_camera(sequence.streams[c], cameras[c], fused_world ? &*fused_world : nullptr, options, rig_pose);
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

  // Outputs and evaluation.
  const auto evaluation_start = Clock::now();
  json metrics;
  metrics["sequence"] = request.rig.string();
  metrics["segmenter"] = segmenters.front()->name();
  metrics["mode"] = mode;
  metrics["dynamic_mode"] = options.slam.tracking.dynamic_mode;
  metrics["calibration"] = calibration_report;
  std::vector<double> read_ms, tracking_ms, segment_ms, recon_ms, reproject_ms, network_eval_ms, latency_ms;
  std::map<std::string, std::vector<double>> recon_step_ms;  // Algorithm 1's steps
  std::vector<double> recon_recomputed;                      // voxels whose outlier statistics were recomputed
  for (std::size_t c = 0; c < cameras.size(); ++c) {
    const CameraResult& cam = cameras[c];
    const RigCameraStream& stream = sequence.streams[c];
    const std::filesystem::path dir = request.out / cam.name;
    std::filesystem::create_directories(dir);
    write_trajectory(dir / "trajectory.txt", cam.trajectory, "orslam run: world_from_cam of every tracked frame");
    write_trajectory(dir / "keyframes.txt", cam.keyframes, "orslam run: world_from_cam of the keyframes");
    write_ply(dir / "table.ply", PointCloudData{cam.table, {}, {}});
    json j;
    j["frames"] = cam.slam_stats.frames;
    j["tracked"] = cam.slam_stats.tracked;
    j["lost"] = cam.slam_stats.lost;
    j["keyframes"] = cam.keyframes.size();
    j["loops_closed"] = cam.slam_stats.loops_closed;
    j["relocalizations"] = cam.slam_stats.relocalizations;
    j["ba_held_keyframes"] = cam.slam_stats.mapping.held_keyframes;  // local BA moves refused
    j["table_points"] = cam.table.size();
    j["keyframes_crowded"] = std::count_if(cam.steps.begin(), cam.steps.end(), [](const KeyframeStep& s) { return s.crowded; });
    if (!stream.ground_truth.empty() && cam.trajectory.size() >= 3) {
      try {
        j["ate"] = ate_to_json(compute_ate(stream.ground_truth, cam.trajectory), false);
        const RpeOptions rpe_options;  // delta 1 s: deg/s and m/s as the paper reports them
        j["rpe"] = rpe_to_json(compute_rpe(stream.ground_truth, cam.trajectory, rpe_options), rpe_options);
      } catch (const DegenerateInputError& e) {
        log.warn(fmt::format("{}: no ATE/RPE ({})", cam.name, e.what()));
      }
    }
    // Evaluated frames SLAM lost whose fused mask came from the rest of the rig.
    const auto fused_by_rig = std::count_if(masks[c].begin(), masks[c].end(), [](const FrameMasks& m) { return m.fused_by_rig; });
    j["lost_frames_fused_by_rig"] = fused_by_rig;
    if (fused_by_rig > 0) {
      log.info(fmt::format("{}: {} evaluated frames its SLAM lost show the fused cloud from where the rig places the camera",
                           cam.name, fused_by_rig));
    }
    const CameraDice dice = evaluate_camera_masks(stream, cam, masks[c], *segmenters[c], dir);
    if (dice.network) {
      j["dice"] = {{"network", dice_to_json(*dice.network)}, {"slam", dice_to_json(*dice.slam)},
                   {"fused", dice_to_json(*dice.fused)}};
    }
    metrics["cameras"][cam.name] = j;
    read_ms.insert(read_ms.end(), cam.read_ms.begin(), cam.read_ms.end());
    latency_ms.insert(latency_ms.end(), cam.latency_ms.begin(), cam.latency_ms.end());
    tracking_ms.push_back(cam.slam_stats.tracking_ms_median);
    for (const KeyframeStep& s : cam.steps) {
      segment_ms.push_back(s.segment_ms);
      if (s.crowded) continue;
      recon_ms.push_back(s.update.total_ms);
      recon_step_ms["back_project"].push_back(s.update.back_project_ms);
      recon_step_ms["icp"].push_back(s.update.icp_ms);
      recon_step_ms["label_evidence"].push_back(s.update.evidence_ms);
      recon_step_ms["merge"].push_back(s.update.merge_ms);
      recon_step_ms["outlier_removal"].push_back(s.update.outlier_ms);
      recon_recomputed.push_back(static_cast<double>(s.update.outlier_recomputed));
    }
    for (const FrameMasks& m : masks[c]) {
      if (m.tracked) reproject_ms.push_back(m.reproject_ms);
    }
    network_eval_ms.insert(network_eval_ms.end(), dice.network_eval_ms.begin(), dice.network_eval_ms.end());
  }
  write_ply(request.out / "global_table.ply", PointCloudData{fused.fusion.points, {}, {}});

  // Completeness (the paper's Fig. 6): every cloud after each keyframe as a fraction
  // of the final fused cloud.
  const double final_points = static_cast<double>(fused.fusion.points.size());
  json completeness = json::array();
  json table_steps = json::array();
  std::vector<double> fusion_ms, table_ms;
  for (const FusionStep& s : fused.steps) {
    json row = {{"timestamp", s.timestamp}, {"keyframe_of", s.camera}};
    for (std::size_t c = 0; c < cameras.size(); ++c) {
      row["cameras"][cameras[c].name] = final_points > 0 ? s.camera_points[c] / final_points : 0.0;
    }
    row["fused"] = final_points > 0 ? s.fused_points / final_points : 0.0;
    completeness.push_back(row);
    if (s.fused) {
      fusion_ms.push_back(s.fusion_ms);
      table_ms.push_back(s.table_ms);
      if (s.table) {
        json t = table_json(*s.table);
        t["timestamp"] = s.timestamp;
        table_steps.push_back(t);
      }
    }
  }
  metrics["completeness"] = {{"final_fused_points", fused.fusion.points.size()}, {"per_keyframe", completeness}};
  if (fused.table) {
    metrics["table"] = table_json(*fused.table);
    metrics["table"]["timestamp"] = fused.timestamp;
    metrics["table"]["per_keyframe"] = table_steps;
  }
  json fusion_json = {{"points", fused.fusion.points.size()}, {"outliers_removed", fused.fusion.outliers_removed},
                      {"timestamp", fused.timestamp}};
  for (const fusion::CameraAlignment& a : fused.fusion.cameras) {
    fusion_json["cameras"][a.name] = {{"points", a.points}, {"icp_applied", a.icp_applied},
                                     {"icp_iterations", a.icp.iterations}, {"icp_rmse", a.icp.rmse},
                                     {"correction", pose_json(a.correction)}};
  }
  metrics["fusion"] = fusion_json;

  // Accuracy of the fused cloud against the true table surface.
  if (const auto room_from_base = room_from_base_at(sequence, fused.timestamp);
      room_from_base && !fused.fusion.points.empty()) {
    if (const auto truth = true_table_surface(sequence, options.evaluation)) {
      const recon::Points fused_room = recon::transform_points(*room_from_base, fused.fusion.points);
      const double fraction = fraction_within(fused_room, *truth, options.evaluation.truth_tolerance);
      metrics["accuracy"] = {{"fused_within_tolerance", fraction},
                             {"tolerance", options.evaluation.truth_tolerance},
                             {"truth_points", truth->size()}};
      for (std::size_t c = 0; c < cameras.size(); ++c) {
        if (!fused.global_from_world[c]) continue;
        const recon::Points cam_room =
            recon::transform_points(*room_from_base * *fused.global_from_world[c], cameras[c].table);
        metrics["accuracy"]["cameras"][cameras[c].name] =
            fraction_within(cam_room, *truth, options.evaluation.truth_tolerance);
      }
    }
  }
  const double evaluation_s = seconds_since(evaluation_start);
  metrics["timing"] = {{"read_ms", median_of(read_ms)},
                       {"tracking_ms", median_of(tracking_ms)},
                       {"segment_ms", median_of(segment_ms)},
                       {"recon_ms", median_of(recon_ms)},
                       {"fusion_ms", median_of(fusion_ms)},
                       {"table_ms", median_of(table_ms)},
                       {"reproject_ms", median_of(reproject_ms)},
                       {"network_eval_ms", median_of(network_eval_ms)},
                       {"cameras_s", cameras_s},
                       {"fusion_s", fusion_s},
                       {"reprojection_s", reprojection_s},
                       {"evaluation_s", evaluation_s},
                       {"pipeline_s", pipeline_s},
                       {"total_s", seconds_since(total_start)}};
  for (const auto& [step, ms] : recon_step_ms) metrics["timing"]["recon_steps_ms"][step] = median_of(ms);
  metrics["timing"]["recon_outlier_recomputed"] = median_of(recon_recomputed);
  if (!latency_ms.empty()) {
    // A live run keeps up when frames are tracked within about one frame interval.
    metrics["timing"]["latency_ms"] = median_of(latency_ms);
    metrics["timing"]["latency_p95_ms"] = percentile(latency_ms, 0.95);
  }
  std::ofstream(request.out / "metrics.json") << metrics.dump(2) << "\n";
  log.info(fmt::format("done: pipeline {:.2f} s, total {:.2f} s -> {}", pipeline_s, seconds_since(total_start),
                       request.out.string()));
  return metrics;
}

}  // namespace

json run_pipeline(const RunRequest& request) {
  const auto total_start = Clock::now();
  request.options.validate();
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
