#include "slam/matcher.h"

#include <limits>

#include "features/descriptor_matching.h"

namespace orslam::slam {
namespace {

using features::descriptor_distance;
using features::kMatchThresholdHigh;
using features::kMatchThresholdLow;

Eigen::Vector2d project_pixel(const FrameGeometry& g, const Eigen::Vector3d& pc) {
  return {g.camera.fx * pc.x() / pc.z() + g.camera.cx, g.camera.fy * pc.y() / pc.z() + g.camera.cy};
}

struct Candidate {
  int index = -1;
  int best = std::numeric_limits<int>::max();
  int second = std::numeric_limits<int>::max();
  int best_level = -1, second_level = -1;
};

template <typename Skip>
Candidate best_in_window(const FrameFeatures& f, const FrameGeometry& g, const Eigen::Vector2d& pixel, double u_right,
                         double radius, int min_level, int max_level, const std::uint8_t* descriptor, Skip skip) {
  Candidate c;
  for (int i : f.in_area(g, pixel.x(), pixel.y(), radius, min_level, max_level)) {
    const auto ui = static_cast<std::size_t>(i);
    if (skip(ui)) continue;
    if (u_right >= 0 && f.u_right[ui] >= 0 && std::abs(u_right - f.u_right[ui]) > radius) continue;
    const int d = descriptor_distance(descriptor, f.descriptors.ptr<std::uint8_t>(i));
    if (d < c.best) {
      c.second = c.best;
      c.second_level = c.best_level;
      c.best = d;
      c.best_level = f.level(ui);
      c.index = i;
    } else if (d < c.second) {
      c.second = d;
      c.second_level = f.level(ui);
    }
  }
  return c;
}

// Drops the matches whose rotation is inconsistent with the dominant ones.
void rotation_check(Frame& current, const std::vector<int>& matched, const std::vector<float>& diffs) {
  for (int r : features::rotation_inconsistent(diffs)) {
    current.landmarks[static_cast<std::size_t>(matched[static_cast<std::size_t>(r)])] = kNoId;
  }
}

}  // namespace

int search_last_frame(Frame& current, const Frame& last, const Map& map, const FrameGeometry& g, double radius_px) {
  const Pose& cw = current.cam_from_world;
  // Forward/backward motion restricts the levels (ORB-SLAM).
  const Eigen::Vector3d t_lc = last.cam_from_world * cw.inverse().translation();
  const double baseline = g.bf / g.camera.fx;
  const bool forward = t_lc.z() > baseline, backward = -t_lc.z() > baseline;
  std::vector<int> matched;
  std::vector<float> diffs;
  for (std::size_t i = 0; i < last.landmarks.size(); ++i) {
    if (last.landmarks[i] == kNoId || last.outlier[i]) continue;
    const Landmark* lm = map.find_landmark(last.landmarks[i]);
    if (lm == nullptr) continue;
    const Eigen::Vector3d pc = cw * lm->position;
    if (pc.z() <= 0) continue;
    const Eigen::Vector2d px = project_pixel(g, pc);
    if (!g.in_bounds(px)) continue;
    const int level = last.features.level(i);
    const double radius = radius_px * g.scales[static_cast<std::size_t>(level)];
    const int min_level = forward ? level : (backward ? 0 : level - 1);
    const int max_level = forward ? g.levels - 1 : (backward ? level : level + 1);
    const double ur = px.x() - g.bf / pc.z();
    const Candidate c = best_in_window(current.features, g, px, ur, radius, std::max(0, min_level), max_level,
                                       lm->descriptor.ptr<std::uint8_t>(),
                                       [&](std::size_t j) { return current.landmarks[j] != kNoId; });
    if (c.index < 0 || c.best > kMatchThresholdHigh) continue;
    current.landmarks[static_cast<std::size_t>(c.index)] = lm->id;
    matched.push_back(c.index);
    diffs.push_back(last.features.keypoints[i].angle - current.features.keypoints[static_cast<std::size_t>(c.index)].angle);
  }
  rotation_check(current, matched, diffs);
  return static_cast<int>(matched.size() - features::rotation_inconsistent(diffs).size());
}

bool project_into_frame(const Landmark& lm, const Pose& cam_from_world, const FrameGeometry& g, ProjectedLandmark& out) {
  const Eigen::Vector3d pc = cam_from_world * lm.position;
  if (pc.z() <= 0) return false;
  const Eigen::Vector2d px = project_pixel(g, pc);
  if (!g.in_bounds(px)) return false;
  const Eigen::Vector3d center = cam_from_world.inverse().translation();
  const Eigen::Vector3d ray = lm.position - center;
  const double distance = ray.norm();
  if (distance < 0.8 * lm.min_distance || distance > 1.2 * lm.max_distance) return false;
  const double view_cos = ray.dot(lm.normal) / distance;
  if (view_cos < 0.5) return false;
  out.id = lm.id;
  out.pixel = px;
  out.u_right = px.x() - g.bf / pc.z();
  out.level = g.predict_level(distance, lm.max_distance);
  out.view_cos = view_cos;
  return true;
}

int search_local_landmarks(Frame& current, const std::vector<ProjectedLandmark>& projected, const Map& map,
                           const FrameGeometry& g, double radius_factor) {
  int matches = 0;
  for (const auto& p : projected) {
    const Landmark* lm = map.find_landmark(p.id);
    if (lm == nullptr) continue;
    const double radius = (p.view_cos > 0.998 ? 2.5 : 4.0) * radius_factor * g.scales[static_cast<std::size_t>(p.level)];
    const Candidate c = best_in_window(current.features, g, p.pixel, p.u_right, radius, std::max(0, p.level - 1),
                                       p.level, lm->descriptor.ptr<std::uint8_t>(), [&](std::size_t j) {
                                         const LandmarkId other = current.landmarks[j];
                                         return other != kNoId && map.has_landmark(other);
                                       });
    if (c.index < 0 || c.best > kMatchThresholdHigh) continue;
    if (c.best_level == c.second_level && c.best > 0.8 * c.second) continue;
    current.landmarks[static_cast<std::size_t>(c.index)] = p.id;
    ++matches;
  }
  return matches;
}

int match_keyframe(Frame& current, const Keyframe& keyframe, const Map& map, double ratio) {
  std::vector<int> kf_rows;
  for (std::size_t i = 0; i < keyframe.landmarks.size(); ++i) {
    if (keyframe.landmarks[i] != kNoId && map.has_landmark(keyframe.landmarks[i])) kf_rows.push_back(static_cast<int>(i));
  }
  if (kf_rows.empty()) return 0;
  std::vector<features::DescriptorMatch> matches;
  if (!keyframe.bow_features.empty() && !current.bow_features.empty()) {
    std::vector<char> has_landmark(keyframe.landmarks.size(), 0);
    for (int i : kf_rows) has_landmark[static_cast<std::size_t>(i)] = 1;
    std::vector<features::RowGroup> groups;
    for (const auto& [node, kf_features] : keyframe.bow_features) {
      const auto frame_node = current.bow_features.find(node);
      if (frame_node == current.bow_features.end()) continue;
      features::RowGroup& group = groups.emplace_back();
      for (std::uint32_t i : kf_features) {
        if (has_landmark[i]) group.query_rows.push_back(static_cast<int>(i));
      }
      group.train_rows.assign(frame_node->second.begin(), frame_node->second.end());
    }
    matches = features::match_within_groups(keyframe.features.descriptors, current.features.descriptors,
                                            kMatchThresholdLow, ratio, groups);
  } else {
    matches = features::match_brute_force(keyframe.features.descriptors, current.features.descriptors,
                                          kMatchThresholdLow, ratio, kf_rows, {});
  }
  std::vector<int> matched;
  std::vector<float> diffs;
  for (const auto& m : matches) {
    const auto t = static_cast<std::size_t>(m.train);
    current.landmarks[t] = keyframe.landmarks[static_cast<std::size_t>(m.query)];
    matched.push_back(m.train);
    diffs.push_back(keyframe.features.keypoints[static_cast<std::size_t>(m.query)].angle - current.features.keypoints[t].angle);
  }
  rotation_check(current, matched, diffs);
  return static_cast<int>(matched.size() - features::rotation_inconsistent(diffs).size());
}

std::vector<std::pair<int, int>> search_for_triangulation(const Keyframe& a, const Keyframe& b, const FrameGeometry& g) {
  // F_ab with x_a^T F_ab x_b = 0 from a_from_b.
  const Pose a_from_b = a.cam_from_world * b.world_from_cam();
  const Eigen::Matrix3d K = g.camera.K();
  const Eigen::Matrix3d K_inv = K.inverse();
  const Eigen::Matrix3d F = K_inv.transpose() * skew(a_from_b.translation()) * a_from_b.rotation() * K_inv;
  // Epipole of a in b: centre of a projected into b.
  const Eigen::Vector3d ca_in_b = b.cam_from_world * a.center();
  const Eigen::Vector2d epipole = ca_in_b.z() > 0 ? project_pixel(g, ca_in_b) : Eigen::Vector2d(-1e9, -1e9);

  std::vector<int> free_b;
  for (std::size_t j = 0; j < b.features.size(); ++j) {
    if (b.landmarks[j] == kNoId && !b.is_excluded(j)) free_b.push_back(static_cast<int>(j));
  }
  std::vector<int> best_a_for_b(b.features.size(), -1), best_dist_b(b.features.size(), kMatchThresholdLow + 1);
  for (std::size_t i = 0; i < a.features.size(); ++i) {
    if (a.landmarks[i] != kNoId || a.is_excluded(i)) continue;
    const Eigen::Vector3d xa(a.features.points[i].x(), a.features.points[i].y(), 1.0);
    const Eigen::Vector3d line = F.transpose() * xa;  // in b
    const double line_norm2 = line.x() * line.x() + line.y() * line.y();
    const bool stereo_a = a.features.u_right[i] >= 0;
    const std::uint8_t* da = a.features.descriptors.ptr<std::uint8_t>(static_cast<int>(i));
    int best = kMatchThresholdLow + 1, best_j = -1;
    for (int j : free_b) {
      const auto uj = static_cast<std::size_t>(j);
      const int d = descriptor_distance(da, b.features.descriptors.ptr<std::uint8_t>(j));
      if (d >= best) continue;
      const Eigen::Vector2d& pb = b.features.points[uj];
      const int level_b = b.features.level(uj);
      if (!stereo_a && b.features.u_right[uj] < 0 &&
          (pb - epipole).squaredNorm() < 100.0 * g.scales[static_cast<std::size_t>(level_b)]) {
        continue;
      }
      const double num = line.x() * pb.x() + line.y() * pb.y() + line.z();
      if (num * num / line_norm2 >= 3.84 * g.sigma2[static_cast<std::size_t>(level_b)]) continue;
      best = d;
      best_j = j;
    }
    if (best_j >= 0 && best < best_dist_b[static_cast<std::size_t>(best_j)]) {
      best_dist_b[static_cast<std::size_t>(best_j)] = best;
      best_a_for_b[static_cast<std::size_t>(best_j)] = static_cast<int>(i);
    }
  }
  std::vector<std::pair<int, int>> pairs;
  std::vector<float> diffs;
  for (std::size_t j = 0; j < best_a_for_b.size(); ++j) {
    if (best_a_for_b[j] < 0) continue;
    pairs.emplace_back(best_a_for_b[j], static_cast<int>(j));
    diffs.push_back(a.features.keypoints[static_cast<std::size_t>(best_a_for_b[j])].angle - b.features.keypoints[j].angle);
  }
  const auto rejected = features::rotation_inconsistent(diffs);
  std::vector<char> drop(pairs.size(), 0);
  for (int r : rejected) drop[static_cast<std::size_t>(r)] = 1;
  std::vector<std::pair<int, int>> kept;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    if (!drop[k]) kept.push_back(pairs[k]);
  }
  return kept;
}

int fuse_into_keyframe(Map& map, KeyframeId keyframe_id, const std::vector<LandmarkId>& landmarks,
                       const FrameGeometry& g, double radius_factor) {
  int fused = 0;
  for (LandmarkId lm_id : landmarks) {
    const Landmark* lm = map.find_landmark(lm_id);
    if (lm == nullptr) continue;
    const Keyframe& kf = map.keyframe(keyframe_id);
    if (lm->observations.contains(keyframe_id)) continue;
    ProjectedLandmark p;
    if (!project_into_frame(*lm, kf.cam_from_world, g, p)) continue;
    const double radius = radius_factor * g.scales[static_cast<std::size_t>(p.level)];
    int best = std::numeric_limits<int>::max(), best_i = -1;
    for (int i : kf.features.in_area(g, p.pixel.x(), p.pixel.y(), radius, std::max(0, p.level - 1), p.level)) {
      const auto ui = static_cast<std::size_t>(i);
      if (kf.is_excluded(ui)) continue;
      const Eigen::Vector2d e = kf.features.points[ui] - p.pixel;
      double chi2 = e.squaredNorm();
      const bool stereo = kf.features.u_right[ui] >= 0;
      if (stereo) chi2 += (kf.features.u_right[ui] - p.u_right) * (kf.features.u_right[ui] - p.u_right);
      if (chi2 * g.inv_sigma2[static_cast<std::size_t>(kf.features.level(ui))] > (stereo ? 7.8 : 5.99)) continue;
      const int d = descriptor_distance(lm->descriptor.ptr<std::uint8_t>(), kf.features.descriptors.ptr<std::uint8_t>(i));
      if (d < best) {
        best = d;
        best_i = i;
      }
    }
    if (best_i < 0 || best > kMatchThresholdLow) continue;
    const LandmarkId existing = kf.landmarks[static_cast<std::size_t>(best_i)];
    if (existing != kNoId && map.has_landmark(existing)) {
      const Landmark& other = map.landmark(existing);
      if (map.observation_count(other) > map.observation_count(*lm)) {
        map.replace_landmark(lm_id, existing);
      } else {
        map.replace_landmark(existing, lm_id);
      }
    } else {
      map.add_observation(lm_id, keyframe_id, best_i);
    }
    ++fused;
  }
  return fused;
}

}  // namespace orslam::slam
