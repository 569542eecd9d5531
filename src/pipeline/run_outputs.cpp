#include "pipeline/run_outputs.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <string>

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include "core/error.h"
#include "core/percentile.h"
#include "core/progress.h"
#include "eval/ate.h"
#include "eval/eval_json.h"
#include "eval/rpe.h"
#include "eval/statistics.h"
#include "io/ply.h"
#include "recon/point_cloud.h"

namespace orslam::pipeline {

namespace {

using nlohmann::json;

double median_of(std::vector<double> values) { return values.empty() ? 0.0 : compute_statistics(std::move(values)).median; }

json pose_json(const Pose& pose) {
  const auto tq = pose_to_tq(pose);
  return json(std::vector<double>(tq.begin(), tq.end()));
}

json vector_json(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

json table_error_json(const fusion::TablePoseError& e) {
  json j = {{"centre", e.centre}, {"top", e.top}, {"tilt_deg", e.tilt * 180.0 / M_PI}, {"yaw_deg", e.yaw * 180.0 / M_PI},
            {"size", vector_json(e.size)}};
  for (std::size_t side = 0; side < 4; ++side) j["sides"][fusion::kTableSideNames[side]] = e.sides[side];
  return j;
}

// The true table surface in the room frame (ground-truth labels, depth and poses), and
// where the base stood at the final fusion.
struct TrueSurface {
  Pose room_from_final_base;
  recon::Points points_room;
};

// Read only where the base's ground truth places the base at the final fusion
// (room_from_final_base).
std::optional<TrueSurface> true_surface(const RunResults& r, const std::optional<Pose>& room_from_final_base,
                                        const EvaluationOptions& options, const std::function<void()>& step) {
  if (!room_from_final_base) return std::nullopt;
  std::optional<recon::Points> points = true_table_surface(r.sequence, options, step);
  if (!points) return std::nullopt;
  return TrueSurface{*room_from_final_base, std::move(*points)};
}

// The true table: estimate_table_geometry on the true surface (so both sides are
// measured alike), in the robot-base frame at time t; computed once, in the base frame
// of the final fusion, and moved with the base from there.
class TrueTable {
 public:
  TrueTable(const RunResults& r, const TrueSurface* truth, const PipelineOptions& options) : results_(r) {
    if (!truth) return;
    room_from_final_base_ = truth->room_from_final_base;
    try {
      table_ = fusion::estimate_table_geometry(recon::transform_points(room_from_final_base_.inverse(), truth->points_room),
                                               options.table);
    } catch (const DegenerateInputError&) {
      // no table in the true surface: no errors to give
    }
  }
  // nullopt without ground truth at t.
  std::optional<fusion::TableGeometry> at(double t) const {
    if (!table_) return std::nullopt;
    const std::optional<Pose> room_from_base = room_from_base_at(results_.sequence, t);
    if (!room_from_base) return std::nullopt;
    return fusion::transformed(*table_, room_from_base->inverse() * room_from_final_base_);
  }

 private:
  const RunResults& results_;
  Pose room_from_final_base_ = Pose::Identity();
  std::optional<fusion::TableGeometry> table_;
};

}  // namespace

void remove_earlier_run_outputs(const std::filesystem::path& out, const std::vector<std::string>& cameras) {
  for (const std::string& camera : cameras) std::filesystem::remove_all(out / camera / "masks");
  std::filesystem::remove_all(out / "report");
  std::filesystem::remove(out / "report.html");
  std::filesystem::remove(out / "tables.jsonl");
}

namespace {

// What the pipeline computed, written before the evaluation, which reads the ground
// truth and may fail on it: each camera's trajectories and cloud, the fused cloud and
// the table's poses.
void write_pipeline_files(const std::filesystem::path& out, const RunResults& results) {
  for (const CameraResult& cam : results.cameras) {
    const std::filesystem::path dir = out / cam.name;
    std::filesystem::create_directories(dir);
    write_trajectory(dir / "trajectory.txt", cam.trajectory, "orslam run: world_from_cam of every tracked frame");
    write_trajectory(dir / "keyframes.txt", cam.keyframes, "orslam run: world_from_cam of the keyframes");
    write_ply(dir / "table.ply", PointCloudData{cam.table, {}, {}});
  }
  write_ply(out / "global_table.ply", PointCloudData{results.fused.fusion.points, {}, {}});
  write_trajectory(out / "table_poses.txt", table_poses(results.fused),
                   "orslam run: base_from_table after each fusion (the robot base at that time; metrics.json table)");
}

// One camera's metrics.json entry and mask files; network_eval_ms gets the network's
// runs on evaluated frames that were no keyframes.
json camera_outputs(const RigCameraStream& stream, const CameraResult& cam, const std::vector<FrameMasks>& masks,
                    Segmenter& segmenter, const std::filesystem::path& dir, RunLog& log,
                    std::vector<double>& network_eval_ms, const std::function<void()>& step) {
  json j;
  j["frames"] = cam.slam_stats.frames;
  j["tracked"] = cam.slam_stats.tracked;
  j["lost"] = cam.slam_stats.lost;
  j["keyframes"] = cam.keyframes.size();
  j["loops_closed"] = cam.slam_stats.loops_closed;
  j["relocalizations"] = cam.slam_stats.relocalizations;
  j["ba_held_keyframes"] = cam.slam_stats.mapping.held_keyframes;  // local BA moves refused
  j["ba_refused_keyframes"] = cam.slam_stats.mapping.refused_keyframes;  // keyframes left out of the map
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
  const auto fused_by_rig = std::count_if(masks.begin(), masks.end(), [](const FrameMasks& m) { return m.fused_by_rig; });
  j["lost_frames_fused_by_rig"] = fused_by_rig;
  if (fused_by_rig > 0) {
    log.info(fmt::format("{}: {} evaluated frames its SLAM lost show the fused cloud from where the rig places the camera",
                         cam.name, fused_by_rig));
  }
  const CameraDice dice = evaluate_camera_masks(stream, cam, masks, segmenter, dir, step);
  if (dice.network) {
    j["dice"] = {{"network", dice_to_json(*dice.network)}, {"slam", dice_to_json(*dice.slam)},
                 {"fused", dice_to_json(*dice.fused)}};
    // Each evaluated frame's too (what orslam report plots, without reading the masks again).
    j["dice"]["network"]["per_frame"] = dice_per_frame_json(*dice.network);
    j["dice"]["slam"]["per_frame"] = dice_per_frame_json(*dice.slam);
    j["dice"]["fused"]["per_frame"] = dice_per_frame_json(*dice.fused);
  }
  network_eval_ms.insert(network_eval_ms.end(), dice.network_eval_ms.begin(), dice.network_eval_ms.end());
  return j;
}

// The completeness curve (the paper's Fig. 6: every cloud after each keyframe as a
// fraction of the final fused cloud) and the table of each fusion, with its error
// against the true table where the sequence has one.
void add_keyframe_curves(const RunResults& r, const TrueTable& true_table, json& metrics) {
  const double final_points = static_cast<double>(r.fused.fusion.points.size());
  json completeness = json::array();
  json table_steps = json::array();
  for (const FusionStep& s : r.fused.steps) {
    json row = {{"timestamp", s.timestamp}, {"keyframe_of", s.camera}};
    for (std::size_t c = 0; c < r.cameras.size(); ++c) {
      row["cameras"][r.cameras[c].name] = final_points > 0 ? s.camera_points[c] / final_points : 0.0;
    }
    row["fused"] = final_points > 0 ? s.fused_points / final_points : 0.0;
    completeness.push_back(row);
    if (s.fused && s.table) {
      json t = table_json(*s.table);
      t["timestamp"] = s.timestamp;
      if (s.latency_ms) t["latency_ms"] = *s.latency_ms;
      if (const auto truth = true_table.at(s.timestamp)) {
        t["error"] = table_error_json(fusion::table_pose_error(*s.table, *truth));
      }
      table_steps.push_back(t);
    }
  }
  metrics["completeness"] = {{"final_fused_points", r.fused.fusion.points.size()}, {"per_keyframe", completeness}};
  if (r.fused.table) {
    metrics["table"] = table_json(*r.fused.table);
    metrics["table"]["timestamp"] = r.fused.timestamp;
    if (const auto truth = true_table.at(r.fused.timestamp)) {
      metrics["table"]["error"] = table_error_json(fusion::table_pose_error(*r.fused.table, *truth));
    }
    metrics["table"]["per_keyframe"] = table_steps;
  } else if (!r.fused.no_table.empty()) {
    metrics["no_table"] = r.fused.no_table;
  }
}

json fusion_json(const FusedMap& fused) {
  json j = {{"points", fused.fusion.points.size()}, {"outliers_removed", fused.fusion.outliers_removed},
            {"timestamp", fused.timestamp}};
  for (const fusion::CameraAlignment& a : fused.fusion.cameras) {
    j["cameras"][a.name] = {{"points", a.points}, {"icp_applied", a.icp_applied}, {"icp_iterations", a.icp.iterations},
                            {"icp_rmse", a.icp.rmse}, {"correction", pose_json(a.correction)}};
  }
  return j;
}

// The fused cloud's and each camera's share within tolerance of the true table
// surface; null without it or without a fused cloud.
json accuracy_json(const RunResults& r, const TrueSurface* truth, const EvaluationOptions& options) {
  if (!truth || r.fused.fusion.points.empty()) return nullptr;
  const Pose& room_from_base = truth->room_from_final_base;
  const recon::Points& truth_room = truth->points_room;
  const recon::Points fused_room = recon::transform_points(room_from_base, r.fused.fusion.points);
  json j = {{"fused_within_tolerance", fraction_within(fused_room, truth_room, options.truth_tolerance)},
            {"tolerance", options.truth_tolerance},
            {"truth_points", truth_room.size()}};
  for (std::size_t c = 0; c < r.cameras.size(); ++c) {
    if (!r.fused.global_from_world[c]) continue;
    const recon::Points cam_room = recon::transform_points(room_from_base * *r.fused.global_from_world[c], r.cameras[c].table);
    j["cameras"][r.cameras[c].name] = fraction_within(cam_room, truth_room, options.truth_tolerance);
  }
  return j;
}

// Per-stage medians over frames and keyframes, and the stages' wall times.
json timing_json(const RunResults& r, const std::vector<double>& network_eval_ms, const StageSeconds& seconds) {
  std::vector<double> read_ms, tracking_ms, segment_ms, recon_ms, reproject_ms, latency_ms, fusion_ms, table_ms,
      table_latency_ms;
  std::map<std::string, std::vector<double>> recon_step_ms;  // Algorithm 1's steps
  std::vector<double> recon_recomputed;                      // voxels whose outlier statistics were recomputed
  for (std::size_t c = 0; c < r.cameras.size(); ++c) {
    const CameraResult& cam = r.cameras[c];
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
    for (const FrameMasks& m : r.masks[c]) {
      if (m.tracked) reproject_ms.push_back(m.reproject_ms);
    }
  }
  for (const FusionStep& s : r.fused.steps) {
    if (s.fused) fusion_ms.push_back(s.fusion_ms), table_ms.push_back(s.table_ms);
    if (s.latency_ms) table_latency_ms.push_back(*s.latency_ms);
  }
  json j = {{"read_ms", median_of(read_ms)},
            {"tracking_ms", median_of(tracking_ms)},
            {"segment_ms", median_of(segment_ms)},
            {"recon_ms", median_of(recon_ms)},
            {"fusion_ms", median_of(fusion_ms)},
            {"table_ms", median_of(table_ms)},
            {"reproject_ms", median_of(reproject_ms)},
            {"network_eval_ms", median_of(network_eval_ms)},
            {"cameras_s", seconds.cameras},
            {"fusion_s", seconds.fusion},
            {"reprojection_s", seconds.reprojection},
            {"pipeline_s", seconds.pipeline}};
  for (const auto& [step, ms] : recon_step_ms) j["recon_steps_ms"][step] = median_of(ms);
  j["recon_outlier_recomputed"] = median_of(recon_recomputed);
  if (!latency_ms.empty()) {
    // A live run keeps up when frames are tracked within about one frame interval.
    j["latency_ms"] = median_of(latency_ms);
    j["latency_p95_ms"] = percentile(latency_ms, 0.95);
  }
  if (!table_latency_ms.empty()) {
    // Live: from a keyframe's arrival to the table pose of its fusion.
    j["table_latency_ms"] = median_of(table_latency_ms);
    j["table_latency_p95_ms"] = percentile(table_latency_ms, 0.95);
  }
  return j;
}

}  // namespace

json table_json(const fusion::TableGeometry& t) {
  json j = {{"plane", {{"normal", vector_json(t.normal)}, {"offset", t.offset}, {"inliers", t.plane_inliers},
                       {"rmse", t.plane_rmse}}},
            {"box", {{"centre", vector_json(t.box_centre_base)}, {"size", vector_json(t.size)}}},
            {"pose", pose_json(t.base_from_table)}};
  if (t.sides_seen) {
    for (std::size_t side = 0; side < 4; ++side) j["sides_seen"][fusion::kTableSideNames[side]] = (*t.sides_seen)[side];
  }
  for (std::size_t side = 0; side < 4; ++side) {
    if (t.sides_extended[side]) j["sides_extended_to_known_size"].push_back(fusion::kTableSideNames[side]);
  }
  return j;
}

json write_run_outputs(const std::filesystem::path& out, const RunResults& results,
                       const std::vector<std::unique_ptr<Segmenter>>& segmenters, const PipelineOptions& options,
                       const StageSeconds& seconds, RunLog& log) {
  const auto start = std::chrono::steady_clock::now();
  write_pipeline_files(out, results);
  json metrics;
  // Each camera's outputs (the network on evaluated frames, the masks' files, DICE) and
  // the true surface share nothing but the log: in parallel unless the run is sequential.
  const std::size_t n = results.cameras.size();
  std::vector<json> camera_metrics(n);
  std::vector<std::vector<double>> camera_eval_ms(n);
  std::optional<TrueSurface> truth;
  const std::optional<Pose> room_from_final_base = room_from_base_at(results.sequence, results.fused.timestamp);
  std::size_t frames = room_from_final_base ? true_surface_frames(results.sequence, options.evaluation) : 0;
  for (const std::vector<FrameMasks>& m : results.masks) frames += m.size();
  Progress progress("evaluate", frames, log.quiet());
  const auto step = [&] { progress.step(); };
  const auto job = [&](std::size_t j) {
    if (j == n) {
      truth = true_surface(results, room_from_final_base, options.evaluation, step);
      return;
    }
    camera_metrics[j] = camera_outputs(results.sequence.streams[j], results.cameras[j], results.masks[j], *segmenters[j],
                                       out / results.cameras[j].name, log, camera_eval_ms[j], step);
  };
  if (options.sequential) {
    for (std::size_t j = 0; j <= n; ++j) job(j);
  } else {
    tbb::parallel_for(std::size_t{0}, n + 1, job);
  }
  progress.finish();
  std::vector<double> network_eval_ms;
  for (std::size_t c = 0; c < n; ++c) {
    metrics["cameras"][results.cameras[c].name] = std::move(camera_metrics[c]);
    network_eval_ms.insert(network_eval_ms.end(), camera_eval_ms[c].begin(), camera_eval_ms[c].end());
  }
  const TrueSurface* truth_surface = truth ? &*truth : nullptr;
  add_keyframe_curves(results, TrueTable(results, truth_surface, options), metrics);
  metrics["fusion"] = fusion_json(results.fused);
  if (json accuracy = accuracy_json(results, truth_surface, options.evaluation); !accuracy.is_null()) {
    metrics["accuracy"] = accuracy;
  }
  metrics["timing"] = timing_json(results, network_eval_ms, seconds);
  metrics["timing"]["evaluation_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return metrics;
}

}  // namespace orslam::pipeline
