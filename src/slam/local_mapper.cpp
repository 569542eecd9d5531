#include "slam/local_mapper.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <unordered_map>
#include <unordered_set>

#include <Eigen/SVD>

#include "slam/matcher.h"

namespace orslam::slam {
namespace {

BaObservation make_observation(const Keyframe& kf, int feature, int pose, int point, const FrameGeometry& g) {
  const auto f = static_cast<std::size_t>(feature);
  return {pose, point, kf.features.points[f], kf.features.u_right[f],
          g.inv_sigma2[static_cast<std::size_t>(kf.features.level(f))]};
}

// Fills points and observations for the given landmarks; keyframes outside `poses` are added fixed.
void add_landmarks(const Map& map, const std::vector<LandmarkId>& landmarks, std::unordered_map<KeyframeId, int>& pose_of,
                   BaJob& job, const FrameGeometry& g) {
  for (LandmarkId lm_id : landmarks) {
    const Landmark& lm = map.landmark(lm_id);
    const int point = static_cast<int>(job.problem.points.size());
    job.problem.points.push_back(lm.position);
    job.landmarks.push_back(lm_id);
    for (const auto& [kf_id, feature] : lm.observations) {
      auto it = pose_of.find(kf_id);
      if (it == pose_of.end()) {
        const Keyframe& kf = map.keyframe(kf_id);
        it = pose_of.emplace(kf_id, static_cast<int>(job.keyframes.size())).first;
        job.keyframes.push_back(kf_id);
        job.problem.cam_from_world.push_back(kf.cam_from_world);
        job.problem.pose_fixed.push_back(1);
      }
      job.problem.observations.push_back(make_observation(map.keyframe(kf_id), feature, it->second, point, g));
      job.observation_ids.emplace_back(lm_id, kf_id);
    }
  }
}

Intrinsics intrinsics_of(const FrameGeometry& g) { return {g.camera.fx, g.camera.fy, g.camera.cx, g.camera.cy, g.bf}; }

}  // namespace

BaJob prepare_local_ba(const Map& map, KeyframeId keyframe, const FrameGeometry& g, const MappingOptions& options) {
  BaJob job;
  job.problem.intrinsics = intrinsics_of(g);
  job.options.iterations_first = options.ba_iterations_first;
  job.options.iterations_second = options.ba_iterations_second;
  std::vector<KeyframeId> local = map.best_covisible(keyframe);
  local.insert(local.begin(), keyframe);
  std::unordered_map<KeyframeId, int> pose_of;
  for (KeyframeId id : local) {
    const Keyframe& kf = map.keyframe(id);
    pose_of[id] = static_cast<int>(job.keyframes.size());
    job.keyframes.push_back(id);
    job.problem.cam_from_world.push_back(kf.cam_from_world);
    job.problem.pose_fixed.push_back(kf.fixed ? 1 : 0);
  }
  std::vector<LandmarkId> landmarks;
  std::unordered_set<LandmarkId> seen;
  for (KeyframeId id : local) {
    for (LandmarkId lm : map.keyframe(id).landmarks) {
      if (lm != kNoId && map.has_landmark(lm) && seen.insert(lm).second) landmarks.push_back(lm);
    }
  }
  add_landmarks(map, landmarks, pose_of, job, g);
  return job;
}

BaJob prepare_global_ba(const Map& map, const FrameGeometry& g, int iterations) {
  BaJob job;
  job.problem.intrinsics = intrinsics_of(g);
  job.options.iterations_first = iterations;
  job.options.iterations_second = 0;
  std::unordered_map<KeyframeId, int> pose_of;
  for (const auto& [id, kf] : map.keyframes()) {
    pose_of[id] = static_cast<int>(job.keyframes.size());
    job.keyframes.push_back(id);
    job.problem.cam_from_world.push_back(kf.cam_from_world);
    job.problem.pose_fixed.push_back(kf.fixed ? 1 : 0);
  }
  std::vector<LandmarkId> landmarks;
  for (const auto& [id, lm] : map.landmarks()) landmarks.push_back(id);
  std::sort(landmarks.begin(), landmarks.end());  // deterministic order
  add_landmarks(map, landmarks, pose_of, job, g);
  return job;
}

BaResult solve_ba(BaJob& job) {
  // Without a fixed pose the problem has a gauge freedom: fix the first one.
  if (!job.problem.pose_fixed.empty() &&
      std::none_of(job.problem.pose_fixed.begin(), job.problem.pose_fixed.end(), [](char c) { return c != 0; })) {
    job.problem.pose_fixed[0] = 1;
  }
  return bundle_adjust(job.problem, job.options);
}

LocalBaOutcome solve_local_ba(BaJob& job, const MappingOptions& options, BaResult& result) {
  const std::vector<Pose> poses = job.problem.cam_from_world;
  const std::vector<Eigen::Vector3d> points = job.problem.points;
  const double max_shift_rad = options.max_ba_shift_deg * M_PI / 180.0;
  const auto excess_of = [&](const CameraPoseChange& change) {
    return std::max(change.centre_distance / options.max_ba_shift_m, change.angle / max_shift_rad);
  };
  LocalBaOutcome outcome;
  for (;; ++outcome.held) {
    result = solve_ba(job);
    if (outcome.held == 0 && !poses.empty()) {
      outcome.keyframe_change = camera_pose_change(job.problem.cam_from_world[0], poses[0]);
      if (!job.problem.pose_fixed[0] && excess_of(outcome.keyframe_change) > 1.0) {
        outcome.keyframe_refused = true;
        job.problem.cam_from_world = poses;
        job.problem.points = points;
        return outcome;
      }
    }
    // The keyframe moved furthest beyond the bound (as a multiple of it) is held, one
    // per solve: a keyframe far off pulls its neighbours along in the same solve.
    std::optional<std::size_t> worst;
    double worst_excess = 1.0;
    for (std::size_t p = 0; p < poses.size(); ++p) {
      if (job.problem.pose_fixed[p]) continue;
      const double excess = excess_of(camera_pose_change(job.problem.cam_from_world[p], poses[p]));
      if (excess > worst_excess) {
        worst_excess = excess;
        worst = p;
      }
    }
    if (!worst || outcome.held == 2) return outcome;
    job.problem.pose_fixed[*worst] = 1;
    job.problem.cam_from_world = poses;
    job.problem.points = points;
  }
}

void apply_ba(Map& map, const BaJob& job, const BaResult& result, const FrameGeometry& g) {
  for (std::size_t i = 0; i < job.observation_ids.size(); ++i) {
    if (!result.inlier[i]) map.erase_observation(job.observation_ids[i].first, job.observation_ids[i].second);
  }
  for (std::size_t p = 0; p < job.keyframes.size(); ++p) {
    if (job.problem.pose_fixed[p] || !map.has_keyframe(job.keyframes[p])) continue;
    map.keyframe(job.keyframes[p]).cam_from_world = job.problem.cam_from_world[p];
  }
  for (std::size_t i = 0; i < job.landmarks.size(); ++i) {
    if (Landmark* lm = map.find_landmark(job.landmarks[i])) {
      lm->position = job.problem.points[i];
      map.update_landmark(lm->id, g);
    }
  }
}

LocalMapper::LocalMapper(const SlamOptions& options, const FrameGeometry& geometry) : options_(options), g_(geometry) {}

void LocalMapper::process_keyframe(Map& map, KeyframeId keyframe) {
  map.keyframe(keyframe).mapped = true;
  for (LandmarkId lm : map.keyframe(keyframe).landmarks) {
    if (lm == kNoId) continue;
    const Landmark* l = map.find_landmark(lm);
    if (l != nullptr && l->first_keyframe == keyframe) recent_.push_back(lm);
  }
  cull_landmarks(map, keyframe);
  triangulate(map, keyframe);
  fuse_neighbours(map, keyframe);
}

void LocalMapper::cull_landmarks(Map& map, KeyframeId current) {
  // ORB-SLAM's MapPointCulling with cnThObs = 3 for RGB-D.
  std::vector<LandmarkId> keep;
  for (LandmarkId id : recent_) {
    const Landmark* lm = map.find_landmark(id);
    if (lm == nullptr) continue;
    const KeyframeId age = current - lm->first_keyframe;
    if (lm->found_ratio() < 0.25 || (age >= 2 && map.observation_count(*lm) <= 3)) {
      map.erase_landmark(id);
      ++stats_.culled_landmarks;
    } else if (age < 3) {
      keep.push_back(id);
    }
  }
  recent_ = std::move(keep);
}

void LocalMapper::triangulate(Map& map, KeyframeId current) {
  const Keyframe& kf1 = map.keyframe(current);
  const Pose T1 = kf1.cam_from_world;
  const Eigen::Vector3d c1 = kf1.center();
  const double baseline_min = g_.bf / g_.camera.fx;
  const double ratio_factor = 1.5 * options_.orb.scale_factor;
  const Eigen::Matrix3d K_inv = g_.camera.K().inverse();
  for (KeyframeId n : map.best_covisible(current, static_cast<std::size_t>(options_.mapping.triangulation_neighbours))) {
    const Keyframe& kf2 = map.keyframe(n);
    const Pose T2 = kf2.cam_from_world;
    const Eigen::Vector3d c2 = kf2.center();
    if ((c2 - c1).norm() < baseline_min) continue;
    for (const auto& [i1, i2] : search_for_triangulation(map.keyframe(current), kf2, g_)) {
      const Keyframe& a = map.keyframe(current);
      const auto u1 = static_cast<std::size_t>(i1), u2 = static_cast<std::size_t>(i2);
      if (a.landmarks[u1] != kNoId || kf2.landmarks[u2] != kNoId) continue;
      const Eigen::Vector3d xn1 = K_inv * a.features.points[u1].homogeneous();
      const Eigen::Vector3d xn2 = K_inv * kf2.features.points[u2].homogeneous();
      const Eigen::Vector3d ray1 = T1.rotation().transpose() * xn1, ray2 = T2.rotation().transpose() * xn2;
      const double cos_rays = ray1.dot(ray2) / (ray1.norm() * ray2.norm());
      const float d1 = a.features.depth[u1], d2 = kf2.features.depth[u2];
      const double cos_stereo1 = d1 > 0 ? std::cos(2.0 * std::atan2(baseline_min / 2.0, d1)) : 2.0;
      const double cos_stereo2 = d2 > 0 ? std::cos(2.0 * std::atan2(baseline_min / 2.0, d2)) : 2.0;
      const double cos_stereo = std::min(cos_stereo1, cos_stereo2);
      Eigen::Vector3d x;
      if (cos_rays < cos_stereo && cos_rays > 0 && (d1 > 0 || d2 > 0 || cos_rays < 0.9998)) {
        // Linear triangulation (DLT) from the two projection matrices.
        const Eigen::Matrix<double, 3, 4> P1 = T1.matrix().topRows<3>(), P2 = T2.matrix().topRows<3>();
        Eigen::Matrix4d A;
        A.row(0) = xn1.x() * P1.row(2) - P1.row(0);
        A.row(1) = xn1.y() * P1.row(2) - P1.row(1);
        A.row(2) = xn2.x() * P2.row(2) - P2.row(0);
        A.row(3) = xn2.y() * P2.row(2) - P2.row(1);
        const Eigen::Vector4d h = Eigen::JacobiSVD<Eigen::Matrix4d>(A, Eigen::ComputeFullV).matrixV().col(3);
        if (std::abs(h.w()) < 1e-12) continue;
        x = h.head<3>() / h.w();
      } else if (d1 > 0 && cos_stereo1 < cos_stereo2) {
        x = a.world_from_cam() * a.features.back_project(g_, u1);
      } else if (d2 > 0 && cos_stereo2 < cos_stereo1) {
        x = kf2.world_from_cam() * kf2.features.back_project(g_, u2);
      } else {
        continue;
      }
      const Eigen::Vector3d p1 = T1 * x, p2 = T2 * x;
      if (p1.z() <= 0 || p2.z() <= 0) continue;
      const Intrinsics k{g_.camera.fx, g_.camera.fy, g_.camera.cx, g_.camera.cy, g_.bf};
      const auto reprojection_ok = [&](const Keyframe& kf, std::size_t f, const Eigen::Vector3d& pc) {
        const Eigen::Vector3d pred = project_stereo(k, pc);
        double e2 = (kf.features.points[f] - pred.head<2>()).squaredNorm();
        const bool stereo = kf.features.u_right[f] >= 0;
        if (stereo) e2 += std::pow(kf.features.u_right[f] - pred.z(), 2);
        return e2 <= (stereo ? 7.8 : 5.991) * g_.sigma2[static_cast<std::size_t>(kf.features.level(f))];
      };
      if (!reprojection_ok(a, u1, p1) || !reprojection_ok(kf2, u2, p2)) continue;
      const double dist1 = (x - c1).norm(), dist2 = (x - c2).norm();
      if (dist1 == 0 || dist2 == 0) continue;
      const double ratio_dist = dist1 / dist2;
      const double ratio_octave = g_.scales[static_cast<std::size_t>(a.features.level(u1))] /
                                  g_.scales[static_cast<std::size_t>(kf2.features.level(u2))];
      if (ratio_dist * ratio_factor < ratio_octave || ratio_dist > ratio_octave * ratio_factor) continue;
      const LandmarkId lm = map.add_landmark(x, current);
      map.add_observation(lm, current, i1);
      map.add_observation(lm, n, i2);
      map.update_landmark(lm, g_);
      recent_.push_back(lm);
      ++stats_.triangulated;
    }
  }
}

void LocalMapper::fuse_neighbours(Map& map, KeyframeId current) {
  std::vector<KeyframeId> targets;
  std::unordered_set<KeyframeId> in_targets{current};
  for (KeyframeId n : map.best_covisible(current, static_cast<std::size_t>(options_.mapping.fuse_neighbours))) {
    if (in_targets.insert(n).second) targets.push_back(n);
  }
  const std::size_t first_ring = targets.size();
  for (std::size_t k = 0; k < first_ring; ++k) {
    for (KeyframeId n2 : map.best_covisible(targets[k], 5)) {
      if (in_targets.insert(n2).second) targets.push_back(n2);
    }
  }
  const auto landmarks_of = [&](KeyframeId id) {
    std::vector<LandmarkId> out;
    for (LandmarkId lm : map.keyframe(id).landmarks) {
      if (lm != kNoId && map.has_landmark(lm)) out.push_back(lm);
    }
    return out;
  };
  for (KeyframeId t : targets) stats_.fused += fuse_into_keyframe(map, t, landmarks_of(current), g_);
  std::vector<LandmarkId> candidates;
  std::unordered_set<LandmarkId> seen;
  for (KeyframeId t : targets) {
    for (LandmarkId lm : landmarks_of(t)) {
      if (seen.insert(lm).second) candidates.push_back(lm);
    }
  }
  stats_.fused += fuse_into_keyframe(map, current, candidates, g_);
  for (LandmarkId lm : landmarks_of(current)) map.update_landmark(lm, g_);
  map.update_connections(current);
}

std::vector<KeyframeId> LocalMapper::cull_keyframes(Map& map, KeyframeId current) {
  std::vector<KeyframeId> erased;
  for (KeyframeId id : map.best_covisible(current)) {
    const Keyframe& kf = map.keyframe(id);
    // A loop's keyframes stay: their loop edge holds the pose graph together (ORB-SLAM too).
    // So do those still queued for mapping (threaded: tracking links them in at once).
    if (kf.fixed || !kf.loop_edges.empty() || !kf.mapped) continue;
    int points = 0, redundant = 0;
    for (std::size_t i = 0; i < kf.landmarks.size(); ++i) {
      const Landmark* lm = kf.landmarks[i] == kNoId ? nullptr : map.find_landmark(kf.landmarks[i]);
      if (lm == nullptr) continue;
      const float depth = kf.features.depth[i];
      if (depth < 0 || depth > g_.close_depth) continue;
      ++points;
      if (map.observation_count(*lm) <= 3) continue;
      const int level = kf.features.level(i);
      int others = 0;
      for (const auto& [other, feature] : lm->observations) {
        if (other == id) continue;
        if (map.keyframe(other).features.level(static_cast<std::size_t>(feature)) <= level + 1 && ++others >= 3) break;
      }
      if (others >= 3) ++redundant;
    }
    if (points > 0 && redundant > options_.mapping.keyframe_redundancy * points) {
      map.erase_keyframe(id);
      if (map.has_keyframe(id)) continue;  // kept: the spanning tree's root
      ++stats_.culled_keyframes;
      erased.push_back(id);
    }
  }
  return erased;
}

}  // namespace orslam::slam
