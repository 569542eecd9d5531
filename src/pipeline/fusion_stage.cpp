#include "pipeline/fusion_stage.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include "core/error.h"
#include "fusion/rig_frames.h"

namespace orslam::pipeline {

namespace {

constexpr double kMaxExtrapolation = 0.1;  // s: a camera's world is placed at most this far beyond its tracked frames

double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

struct Event {
  double timestamp;
  std::size_t camera, step;
};

// T_kin(t) for a camera on the OP link (identity on the base: rig_frames.h ignores it);
// nullopt when t lies outside the kinematics.
std::optional<Pose> op_from_base_for(Mount mount, const Trajectory& kinematics, double t) {
  if (mount == Mount::base) return Pose::Identity();
  try {
    return fusion::op_from_base_at(kinematics, t);
  } catch (const DegenerateInputError&) {
    return std::nullopt;
  }
}

}  // namespace

std::optional<Pose> base_from_world_at(Mount mount, const std::optional<Pose>& cam_from_mount,
                                       const Trajectory& kinematics, const Trajectory& trajectory, double t) {
  if (!cam_from_mount || trajectory.empty()) return std::nullopt;
  if (t < trajectory.front().timestamp - kMaxExtrapolation || t > trajectory.back().timestamp + kMaxExtrapolation) {
    return std::nullopt;
  }
  const auto at_frame = [&](const StampedPose& p) -> std::optional<Pose> {
    const std::optional<Pose> op_from_base = op_from_base_for(mount, kinematics, p.timestamp);
    if (!op_from_base) return std::nullopt;
    return fusion::base_from_world(mount, *cam_from_mount, *op_from_base, p.pose);
  };
  const std::size_t after = first_pose_from(trajectory, t);
  if (after == trajectory.size()) return at_frame(trajectory.back());
  if (after == 0 || trajectory[after].timestamp == t) return at_frame(trajectory[after]);
  // Between two tracked frames, the world's pose in the base frame at each, interpolated:
  // it moves only as the base does, smoothly, where the camera's own pose also swings
  // with the OP link — across a stretch of lost tracking too.
  const StampedPose& before = trajectory[after - 1];
  const std::optional<Pose> from = at_frame(before), to = at_frame(trajectory[after]);
  if (!from || !to) return std::nullopt;
  return interpolate(*from, *to, (t - before.timestamp) / (trajectory[after].timestamp - before.timestamp));
}

std::pair<std::size_t, std::size_t> evidence_steps(const CameraResult& camera, double t, bool final_fusion,
                                                   int max_views) {
  std::size_t end = 0;
  while (end < camera.steps.size() && (final_fusion || camera.steps[end].timestamp <= t + 1e-9)) ++end;
  const auto n = static_cast<std::size_t>(std::max(max_views, 0));
  return {n == 0 || end <= n ? 0 : end - n, end};
}

namespace {

// The camera's last keyframe up to time t (its cloud as it stood then), or null.
const KeyframeStep* step_at(const CameraResult& camera, double t) {
  const std::size_t end = evidence_steps(camera, t, false, 1).second;
  return end == 0 ? nullptr : &camera.steps[end - 1];
}

// Every camera's cloud as it stood at time t (final: its last cloud) in the base frame
// at t, and the keyframes up to t of the cameras taking part for the label evidence.
struct Gathered {
  std::vector<fusion::CameraCloud> clouds;
  std::vector<std::optional<Pose>> base_from_world;  // per camera: which ones took part
  std::vector<fusion::EvidenceView> views;
};

Gathered gather(const RigSequence& sequence, const RigExtrinsics& calibration, const std::vector<CameraResult>& cameras,
                double t, bool final_clouds, int max_views_per_camera) {
  Gathered g;
  g.base_from_world.assign(cameras.size(), std::nullopt);
  for (std::size_t c = 0; c < cameras.size(); ++c) {
    // The camera's cloud as it stood at t is its last step up to t, the newest of its views.
    const auto [first, end] = evidence_steps(cameras[c], t, final_clouds, max_views_per_camera);
    const KeyframeStep* step = end == 0 ? nullptr : &cameras[c].steps[end - 1];
    if (!step || !step->cloud || step->cloud->empty()) continue;
    const RigCamera& camera = sequence.config.camera(cameras[c].name);
    const auto base_from_world = base_from_world_at(camera.mount, camera_on_mount(calibration, sequence.config.cameras, camera),
                                                    sequence.kinematics, cameras[c].trajectory, t);
    if (!base_from_world) continue;
    g.clouds.push_back({cameras[c].name, *step->cloud, *base_from_world, step->normals ? *step->normals : recon::Normals{}});
    g.base_from_world[c] = base_from_world;
    const CameraIntrinsics& intrinsics = camera.intrinsics;
    for (std::size_t i = first; i < end; ++i) {
      const KeyframeStep& s = cameras[c].steps[i];
      g.views.push_back({g.clouds.size() - 1, s.update.world_from_cam_refined, intrinsics.camera, intrinsics.depth_scale,
                         s.depth, s.table_mask.unpack()});
    }
  }
  return g;
}

struct Fusion {
  Gathered gathered;
  fusion::FusionResult result;
  std::optional<fusion::TableGeometry> table;
  std::string no_table;  // why there is no table (estimate_table_geometry's error)
  double fusion_ms = 0.0, table_ms = 0.0;
};

// The fusion's keyframe views with their cameras placed in the fused frame.
std::vector<fusion::DepthView> depth_views(const Fusion& f) {
  std::vector<fusion::DepthView> views;
  for (const fusion::EvidenceView& v : f.gathered.views) {
    if (v.cloud >= f.result.cameras.size()) continue;
    const Pose global_from_cam =
        f.result.cameras[v.cloud].correction * f.gathered.clouds[v.cloud].base_from_points * v.points_from_cam;
    views.push_back({v.camera, global_from_cam.inverse(), v.depth, v.depth_scale});
  }
  return views;
}

// One fusion (Algorithm 2) of the clouds as they stood at time t, and the table in it.
Fusion fuse(const RigSequence& sequence, const RigExtrinsics& calibration, const std::vector<CameraResult>& cameras,
            const PipelineOptions& options, double t, bool final_clouds) {
  Fusion f;
  auto start = std::chrono::steady_clock::now();
  f.gathered = gather(sequence, calibration, cameras, t, final_clouds, options.fusion_max_views_per_camera);
  if (!f.gathered.clouds.empty()) f.result = fusion::fuse_clouds(f.gathered.clouds, options.fusion, f.gathered.views);
  f.fusion_ms = ms_since(start);
  start = std::chrono::steady_clock::now();
  try {
    f.table = fusion::estimate_table_geometry(f.result.points, options.table);
  } catch (const DegenerateInputError& e) {
    f.table = std::nullopt;
    f.no_table = e.what();
  }
  if (f.table) {
    f.table->sides_seen = fusion::seen_table_sides(*f.table, depth_views(f), options.table_sides);
    fusion::extend_to_known_size(*f.table, options.table_sides);
  }
  f.table_ms = ms_since(start);
  return f;
}

void record(FusionStep& step, const Fusion& f) {
  step.fused = true;
  step.fused_points = f.result.points.size();
  step.table = f.table;
  step.fusion_ms = f.fusion_ms;
  step.table_ms = f.table_ms;
}

// Camera `camera`'s keyframe at t, not fused yet: every camera's cloud size then.
FusionStep keyframe_step(const std::vector<CameraResult>& cameras, std::size_t camera, double t) {
  FusionStep step;
  step.timestamp = t;
  step.camera = cameras[camera].name;
  for (const CameraResult& c : cameras) {
    const KeyframeStep* at = step_at(c, t);
    step.camera_points.push_back(at ? at->cloud_points : 0);
  }
  return step;
}

}  // namespace

FusionStep fuse_keyframe(const RigSequence& sequence, const RigExtrinsics& calibration,
                         const std::vector<CameraResult>& cameras, const PipelineOptions& options, std::size_t camera,
                         double t) {
  FusionStep step = keyframe_step(cameras, camera, t);
  record(step, fuse(sequence, calibration, cameras, options, t, false));
  return step;
}

FusedMap run_fusion(const RigSequence& sequence, const RigExtrinsics& calibration,
                    const std::vector<CameraResult>& cameras, const PipelineOptions& options,
                    const std::vector<FusionStep>* fused_live) {
  const std::size_t n = cameras.size();
  std::vector<Event> events;
  for (std::size_t c = 0; c < n; ++c) {
    for (std::size_t s = 0; s < cameras[c].steps.size(); ++s) events.push_back({cameras[c].steps[s].timestamp, c, s});
  }
  std::stable_sort(events.begin(), events.end(), [](const Event& a, const Event& b) { return a.timestamp < b.timestamp; });

  FusedMap map;
  map.global_from_world.assign(n, std::nullopt);  // none until the final fusion aligns a camera
  std::vector<std::size_t> fused_steps;  // every fusion_every_keyframes-th keyframe
  for (std::size_t e = 0; e < events.size(); ++e) {
    FusionStep step = keyframe_step(cameras, events[e].camera, events[e].timestamp);
    const auto live = !fused_live ? std::vector<FusionStep>::const_iterator{}
                                  : std::find_if(fused_live->begin(), fused_live->end(), [&](const FusionStep& f) {
                                      return f.camera == step.camera && f.timestamp == step.timestamp;
                                    });
    if (fused_live && live != fused_live->end()) {
      // A live run fused this keyframe as it came, with the poses known then.
      std::vector<std::size_t> camera_points = std::move(step.camera_points);
      step = *live;
      step.camera_points = std::move(camera_points);
    } else if (!fused_live && (e + 1) % static_cast<std::size_t>(options.fusion_every_keyframes) == 0) {
      fused_steps.push_back(e);
    }
    map.steps.push_back(std::move(step));
  }

  // The final fusion: all clouds complete, at the latest time every camera has a pose.
  double t_final = std::numeric_limits<double>::infinity();
  for (const CameraResult& c : cameras) {
    if (!c.trajectory.empty() && !c.steps.empty()) t_final = std::min(t_final, c.trajectory.back().timestamp);
  }
  Fusion final_fusion;
  // The fusions at different times share nothing: they run in parallel.
  tbb::parallel_invoke(
      [&] {
        if (std::isfinite(t_final)) final_fusion = fuse(sequence, calibration, cameras, options, t_final, true);
      },
      [&] {
        tbb::parallel_for(std::size_t{0}, fused_steps.size(), [&](std::size_t f) {
          FusionStep& step = map.steps[fused_steps[f]];
          record(step, fuse(sequence, calibration, cameras, options, step.timestamp, false));
        });
      });
  std::size_t fused_points = 0;
  for (FusionStep& step : map.steps) {
    if (step.fused) fused_points = step.fused_points;
    step.fused_points = fused_points;
  }
  if (!std::isfinite(t_final)) {
    map.no_table = "no camera tracked a keyframe";
    return map;
  }
  map.timestamp = t_final;
  map.fusion = std::move(final_fusion.result);
  map.table = final_fusion.table;
  map.no_table = final_fusion.no_table;
  const Gathered& g = final_fusion.gathered;
  for (std::size_t c = 0; c < n; ++c) {
    if (!g.base_from_world[c]) continue;
    for (const fusion::CameraAlignment& a : map.fusion.cameras) {
      if (a.name == cameras[c].name) map.global_from_world[c] = a.correction * *g.base_from_world[c];
    }
  }
  return map;
}

Trajectory table_poses(const FusedMap& fused) {
  Trajectory poses;
  // In time order; a pose at a time already there takes its place.
  const auto put = [&](double t, const fusion::TableGeometry& table) {
    const std::size_t at = first_pose_from(poses, t);
    if (at < poses.size() && poses[at].timestamp == t) {
      poses[at].pose = table.base_from_table;
    } else {
      poses.insert(poses.begin() + static_cast<std::ptrdiff_t>(at), {t, table.base_from_table});
    }
  };
  for (const FusionStep& s : fused.steps) {
    if (s.fused && s.table) put(s.timestamp, *s.table);
  }
  if (fused.table) put(fused.timestamp, *fused.table);
  return poses;
}

std::optional<Pose> world_from_camera_by_rig(const RigSequence& sequence, const RigExtrinsics& calibration,
                                             const std::vector<CameraResult>& cameras, const FusedMap& fused,
                                             std::size_t c, double t) {
  if (!fused.global_from_world[c]) return std::nullopt;
  const RigCamera& camera = sequence.config.camera(cameras[c].name);
  const std::optional<Pose> cam_from_mount = camera_on_mount(calibration, sequence.config.cameras, camera);
  if (!cam_from_mount) return std::nullopt;
  const std::optional<Pose> op_from_base = op_from_base_for(camera.mount, sequence.kinematics, t);
  if (!op_from_base) return std::nullopt;
  const Pose base_from_cam = fusion::base_from_camera(camera.mount, *cam_from_mount, *op_from_base);
  for (std::size_t d = 0; d < cameras.size(); ++d) {
    if (d == c || !fused.global_from_world[d]) continue;
    const RigCamera& other = sequence.config.camera(cameras[d].name);
    const std::optional<Pose> base_from_world_d = base_from_world_at(
        other.mount, camera_on_mount(calibration, sequence.config.cameras, other), sequence.kinematics, cameras[d].trajectory, t);
    if (!base_from_world_d) continue;
    const Pose global_from_cam = *fused.global_from_world[d] * base_from_world_d->inverse() * base_from_cam;
    return fused.global_from_world[c]->inverse() * global_from_cam;
  }
  return std::nullopt;
}

}  // namespace orslam::pipeline
