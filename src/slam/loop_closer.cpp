#include "slam/loop_closer.h"

#include <algorithm>
#include <random>
#include <set>
#include <unordered_map>
#include <unordered_set>

#include "core/error.h"
#include "features/descriptor_matching.h"
#include "geometry/alignment.h"
#include "slam/pose_graph.h"

namespace orslam::slam {
namespace {

constexpr double kInlierDistance = 0.05;   // metres between corresponding landmarks after alignment
constexpr int kRansacIterations = 300;
constexpr int kEssentialCovisibility = 100;  // ORB-SLAM's essential graph threshold

Pose align(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& dst,
           const std::vector<int>& idx) {
  Eigen::Matrix3Xd a(3, static_cast<Eigen::Index>(idx.size())), b(3, static_cast<Eigen::Index>(idx.size()));
  for (std::size_t k = 0; k < idx.size(); ++k) {
    a.col(static_cast<Eigen::Index>(k)) = src[static_cast<std::size_t>(idx[k])];
    b.col(static_cast<Eigen::Index>(k)) = dst[static_cast<std::size_t>(idx[k])];
  }
  return align_umeyama(a, b, false).rigid();
}

}  // namespace

LoopClosure close_loop(Map& map, KeyframeId current, KeyframeId candidate, const FrameGeometry& g,
                       const LoopOptions& options) {
  LoopClosure result;
  const Keyframe& cur = map.keyframe(current);
  const Keyframe& cand = map.keyframe(candidate);
  std::vector<int> rows_cur, rows_cand;
  for (std::size_t i = 0; i < cur.landmarks.size(); ++i) {
    if (cur.landmarks[i] != kNoId && map.has_landmark(cur.landmarks[i])) rows_cur.push_back(static_cast<int>(i));
  }
  for (std::size_t i = 0; i < cand.landmarks.size(); ++i) {
    if (cand.landmarks[i] != kNoId && map.has_landmark(cand.landmarks[i])) rows_cand.push_back(static_cast<int>(i));
  }
  const auto matches = features::match_brute_force(cur.features.descriptors, cand.features.descriptors,
                                                   features::kMatchThresholdLow, 0.75, rows_cur, rows_cand);
  std::vector<std::pair<LandmarkId, LandmarkId>> pairs;
  std::vector<Eigen::Vector3d> src, dst;
  for (const auto& m : matches) {
    const LandmarkId a = cur.landmarks[static_cast<std::size_t>(m.query)];
    const LandmarkId b = cand.landmarks[static_cast<std::size_t>(m.train)];
    if (a == b) continue;
    pairs.emplace_back(a, b);
    src.push_back(map.landmark(a).position);
    dst.push_back(map.landmark(b).position);
  }
  if (static_cast<int>(pairs.size()) < options.min_inliers) return result;

  // RANSAC: corrected_from_drifted maps the current side onto the loop side.
  std::mt19937 rng(static_cast<unsigned>(current));
  std::uniform_int_distribution<int> pick(0, static_cast<int>(pairs.size()) - 1);
  std::vector<int> best_inliers;
  for (int it = 0; it < kRansacIterations; ++it) {
    std::vector<int> sample{pick(rng), pick(rng), pick(rng)};
    if (sample[0] == sample[1] || sample[1] == sample[2] || sample[0] == sample[2]) continue;
    Pose t;
    try {
      t = align(src, dst, sample);
    } catch (const DegenerateInputError&) {
      continue;
    }
    std::vector<int> inliers;
    for (std::size_t k = 0; k < src.size(); ++k) {
      if ((t * src[k] - dst[k]).norm() < kInlierDistance) inliers.push_back(static_cast<int>(k));
    }
    if (inliers.size() > best_inliers.size()) best_inliers = std::move(inliers);
  }
  result.inliers = static_cast<int>(best_inliers.size());
  if (result.inliers < options.min_inliers) return result;
  const Pose correction = align(src, dst, best_inliers);

  // Poses before any change (for the odometry edges of the pose graph).
  std::unordered_map<KeyframeId, Pose> old_world_from_cam;
  for (const auto& [id, kf] : map.keyframes()) old_world_from_cam[id] = kf.world_from_cam();

  // Correct the current keyframe's neighbourhood and the landmarks it sees.
  std::vector<KeyframeId> group = map.best_covisible(current);
  group.push_back(current);
  const std::unordered_set<KeyframeId> in_group(group.begin(), group.end());
  if (in_group.contains(candidate)) return result;
  // Each landmark moved here, with the group keyframe it moved with: after the pose graph
  // it follows that keyframe, not its reference (which may lie outside the group: it
  // would be moved twice). ORB-SLAM's mnCorrectedReference.
  std::unordered_map<LandmarkId, KeyframeId> corrected_by;
  for (KeyframeId id : group) {
    Keyframe& kf = map.keyframe(id);
    if (kf.fixed) continue;
    kf.cam_from_world = (correction * old_world_from_cam[id]).inverse();
    for (LandmarkId lm : kf.landmarks) {
      if (lm != kNoId && map.has_landmark(lm) && corrected_by.emplace(lm, id).second) {
        map.landmark(lm).position = correction * map.landmark(lm).position;
      }
    }
  }
  for (std::size_t k : std::vector<std::size_t>(best_inliers.begin(), best_inliers.end())) {
    if (map.has_landmark(pairs[k].first) && map.has_landmark(pairs[k].second)) {
      map.replace_landmark(pairs[k].first, pairs[k].second);
    }
  }
  map.keyframe(current).loop_edges.insert(candidate);
  map.keyframe(candidate).loop_edges.insert(current);
  std::unordered_map<KeyframeId, std::map<KeyframeId, int>> old_covisibility;
  for (KeyframeId id : group) old_covisibility[id] = map.keyframe(id).covisibility;
  for (KeyframeId id : group) map.update_connections(id);

  // Essential graph: spanning tree, strong covisibility and loop edges.
  std::vector<KeyframeId> ids;
  std::unordered_map<KeyframeId, int> index;
  std::vector<Pose> poses;
  std::vector<char> fixed;
  for (const auto& [id, kf] : map.keyframes()) {
    index[id] = static_cast<int>(ids.size());
    ids.push_back(id);
    poses.push_back(kf.world_from_cam());
    fixed.push_back(kf.fixed ? 1 : 0);
  }
  std::vector<PoseGraphEdge> edges;
  std::set<std::pair<KeyframeId, KeyframeId>> added;
  const auto add_edge = [&](KeyframeId a, KeyframeId b, bool use_new) {
    if (a == b || !index.contains(a) || !index.contains(b)) return;
    const auto key = std::minmax(a, b);
    if (!added.insert(key).second) return;
    const Pose a_from_b = use_new ? poses[static_cast<std::size_t>(index[a])].inverse() * poses[static_cast<std::size_t>(index[b])]
                                  : old_world_from_cam[a].inverse() * old_world_from_cam[b];
    edges.push_back({index[a], index[b], a_from_b, 1.0});
  };
  for (const auto& [id, kf] : map.keyframes()) {
    for (KeyframeId other : kf.loop_edges) add_edge(id, other, true);
  }
  // New links that the fusion created between the group and the rest are loop edges too.
  for (KeyframeId id : group) {
    for (const auto& [other, weight] : map.keyframe(id).covisibility) {
      if (!in_group.contains(other) && !old_covisibility[id].contains(other)) add_edge(id, other, true);
    }
  }
  for (const auto& [id, kf] : map.keyframes()) {
    if (kf.parent != kNoId) add_edge(id, kf.parent, false);
    for (const auto& [other, weight] : kf.covisibility) {
      if (weight >= kEssentialCovisibility) add_edge(id, other, false);
    }
  }
  const std::vector<Pose> before = poses;
  optimize_pose_graph(poses, fixed, edges);
  for (std::size_t k = 0; k < ids.size(); ++k) {
    if (!fixed[k]) map.keyframe(ids[k]).cam_from_world = poses[k].inverse();
  }
  // Landmarks follow the keyframe that corrected them, the others their reference keyframe.
  std::vector<LandmarkId> landmark_ids;
  for (const auto& [id, lm] : map.landmarks()) landmark_ids.push_back(id);
  for (LandmarkId id : landmark_ids) {
    Landmark& lm = map.landmark(id);
    const auto by = corrected_by.find(id);
    auto it = index.find(by != corrected_by.end() ? by->second : lm.reference);
    if (it == index.end()) continue;
    const auto k = static_cast<std::size_t>(it->second);
    lm.position = poses[k] * (before[k].inverse() * lm.position);
    map.update_landmark(id, g);
  }
  result.closed = true;
  result.loop_keyframe = candidate;
  return result;
}

}  // namespace orslam::slam
