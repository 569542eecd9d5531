#include "slam/map.h"

#include <algorithm>

#include <fmt/format.h>

#include "core/error.h"
#include "features/descriptor_matching.h"

namespace orslam::slam {

KeyframeId Map::add_keyframe(Keyframe keyframe) {
  const KeyframeId id = next_keyframe_id_++;
  keyframe.id = id;
  keyframe.landmarks.resize(keyframe.features.size(), kNoId);
  keyframes_.emplace(id, std::move(keyframe));
  return id;
}

LandmarkId Map::add_landmark(const Eigen::Vector3d& position, KeyframeId reference) {
  const LandmarkId id = next_landmark_id_++;
  Landmark lm;
  lm.id = id;
  lm.position = position;
  lm.reference = reference;
  lm.first_keyframe = reference;
  landmarks_.emplace(id, std::move(lm));
  return id;
}

Keyframe& Map::keyframe(KeyframeId id) {
  auto it = keyframes_.find(id);
  if (it == keyframes_.end()) throw Error(fmt::format("map: no keyframe {}", id));
  return it->second;
}
const Keyframe& Map::keyframe(KeyframeId id) const { return const_cast<Map*>(this)->keyframe(id); }
Landmark& Map::landmark(LandmarkId id) {
  auto it = landmarks_.find(id);
  if (it == landmarks_.end()) throw Error(fmt::format("map: no landmark {}", id));
  return it->second;
}
const Landmark& Map::landmark(LandmarkId id) const { return const_cast<Map*>(this)->landmark(id); }
const Keyframe* Map::find_keyframe(KeyframeId id) const {
  auto it = keyframes_.find(id);
  return it == keyframes_.end() ? nullptr : &it->second;
}
const Landmark* Map::find_landmark(LandmarkId id) const {
  auto it = landmarks_.find(id);
  return it == landmarks_.end() ? nullptr : &it->second;
}
Landmark* Map::find_landmark(LandmarkId id) {
  auto it = landmarks_.find(id);
  return it == landmarks_.end() ? nullptr : &it->second;
}

void Map::add_observation(LandmarkId landmark_id, KeyframeId keyframe_id, int feature) {
  Keyframe& kf = keyframe(keyframe_id);
  Landmark& lm = landmark(landmark_id);
  if (lm.observations.contains(keyframe_id)) return;
  kf.landmarks[static_cast<std::size_t>(feature)] = landmark_id;
  lm.observations[keyframe_id] = feature;
}

void Map::erase_observation(LandmarkId landmark_id, KeyframeId keyframe_id) {
  Landmark* lm = find_landmark(landmark_id);
  if (lm == nullptr) return;
  auto it = lm->observations.find(keyframe_id);
  if (it == lm->observations.end()) return;
  Keyframe& kf = keyframe(keyframe_id);
  kf.landmarks[static_cast<std::size_t>(it->second)] = kNoId;
  lm->observations.erase(it);
  if (lm->reference == keyframe_id && !lm->observations.empty()) lm->reference = lm->observations.begin()->first;
  if (observation_count(*lm) <= 2) erase_landmark(landmark_id);
}

void Map::erase_landmark(LandmarkId landmark_id) {
  auto it = landmarks_.find(landmark_id);
  if (it == landmarks_.end()) return;
  for (const auto& [kf_id, feature] : it->second.observations) {
    Keyframe& kf = keyframe(kf_id);
    if (kf.landmarks[static_cast<std::size_t>(feature)] == landmark_id) kf.landmarks[static_cast<std::size_t>(feature)] = kNoId;
  }
  landmarks_.erase(it);
}

void Map::replace_landmark(LandmarkId from, LandmarkId into) {
  if (from == into) return;
  Landmark* src = find_landmark(from);
  Landmark* dst = find_landmark(into);
  if (src == nullptr || dst == nullptr) return;
  for (const auto& [kf_id, feature] : src->observations) {
    Keyframe& kf = keyframe(kf_id);
    if (!dst->observations.contains(kf_id)) {
      kf.landmarks[static_cast<std::size_t>(feature)] = into;
      dst->observations[kf_id] = feature;
    } else {
      kf.landmarks[static_cast<std::size_t>(feature)] = kNoId;
    }
  }
  dst->visible += src->visible;
  dst->found += src->found;
  src->observations.clear();
  landmarks_.erase(from);
}

void Map::update_landmark(LandmarkId landmark_id, const FrameGeometry& g) {
  Landmark* lm = find_landmark(landmark_id);
  if (lm == nullptr || lm->observations.empty()) return;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  std::vector<const std::uint8_t*> descriptors;
  for (const auto& [kf_id, feature] : lm->observations) {
    const Keyframe& kf = keyframe(kf_id);
    const Eigen::Vector3d ray = lm->position - kf.center();
    normal += ray.normalized();
    descriptors.push_back(kf.features.descriptors.ptr<std::uint8_t>(feature));
  }
  lm->normal = normal.normalized();
  const Keyframe& ref = keyframe(lm->reference);
  const int ref_feature = lm->observations.contains(lm->reference) ? lm->observations.at(lm->reference)
                                                                    : lm->observations.begin()->second;
  const int level = ref.features.level(static_cast<std::size_t>(ref_feature));
  const double distance = (lm->position - ref.center()).norm();
  lm->max_distance = distance * g.scales[static_cast<std::size_t>(level)];
  lm->min_distance = lm->max_distance / g.scales.back();
  const int best = features::most_central_descriptor(descriptors);
  auto it = lm->observations.begin();
  std::advance(it, best);
  lm->descriptor = keyframe(it->first).features.descriptors.row(it->second).clone();
}

void Map::update_connections(KeyframeId keyframe_id) {
  Keyframe& kf = keyframe(keyframe_id);
  std::map<KeyframeId, int> counts;
  for (LandmarkId lm_id : kf.landmarks) {
    if (lm_id == kNoId) continue;
    const Landmark* lm = find_landmark(lm_id);
    if (lm == nullptr) continue;
    for (const auto& [other, feature] : lm->observations) {
      if (other != keyframe_id) counts[other]++;
    }
  }
  // Drop this keyframe from the old neighbours, then add the new weights.
  for (const auto& [other, weight] : kf.covisibility) {
    if (auto it = keyframes_.find(other); it != keyframes_.end()) it->second.covisibility.erase(keyframe_id);
  }
  kf.covisibility.clear();
  KeyframeId best = kNoId;
  int best_weight = 0;
  for (const auto& [other, weight] : counts) {
    if (weight > best_weight) {
      best_weight = weight;
      best = other;
    }
    if (weight >= kCovisibilityThreshold) {
      kf.covisibility[other] = weight;
      keyframe(other).covisibility[keyframe_id] = weight;
    }
  }
  if (kf.covisibility.empty() && best != kNoId) {
    kf.covisibility[best] = best_weight;
    keyframe(best).covisibility[keyframe_id] = best_weight;
  }
  if (kf.parent == kNoId && !kf.fixed && best != kNoId) {
    kf.parent = best;
    keyframe(best).children.insert(keyframe_id);
  }
}

std::vector<KeyframeId> Map::best_covisible(KeyframeId keyframe_id, std::size_t n, int min_weight) const {
  const Keyframe& kf = keyframe(keyframe_id);
  std::vector<std::pair<int, KeyframeId>> sorted;
  for (const auto& [other, weight] : kf.covisibility) {
    if (weight >= min_weight) sorted.emplace_back(weight, other);
  }
  std::sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first > b.first : a.second < b.second;
  });
  std::vector<KeyframeId> out;
  for (const auto& [weight, id] : sorted) {
    if (n != 0 && out.size() >= n) break;
    out.push_back(id);
  }
  return out;
}

void Map::erase_keyframe(KeyframeId keyframe_id) {
  Keyframe& kf = keyframe(keyframe_id);
  if (kf.fixed || kf.parent == kNoId) return;
  for (std::size_t i = 0; i < kf.landmarks.size(); ++i) {
    if (kf.landmarks[i] != kNoId) erase_observation(kf.landmarks[i], keyframe_id);
  }
  for (const auto& [other, weight] : kf.covisibility) keyframe(other).covisibility.erase(keyframe_id);
  for (KeyframeId other : kf.loop_edges) keyframe(other).loop_edges.erase(keyframe_id);
  // Children move to the parent (ORB-SLAM picks among candidates by covisibility; the
  // parent always exists and keeps the tree connected).
  Keyframe& parent = keyframe(kf.parent);
  parent.children.erase(keyframe_id);
  for (KeyframeId child : kf.children) {
    keyframe(child).parent = kf.parent;
    parent.children.insert(child);
  }
  erased_[keyframe_id] = {kf.parent, parent.cam_from_world * kf.world_from_cam()};
  keyframes_.erase(keyframe_id);
}

KeyframeId Map::resolve(KeyframeId id, Pose& live_from_cam) const {
  live_from_cam = Pose::Identity();
  while (!keyframes_.contains(id)) {
    const ErasedKeyframe& e = erased_.at(id);
    live_from_cam = e.parent_from_cam * live_from_cam;
    id = e.parent;
  }
  return id;
}

int Map::tracked_landmarks(KeyframeId keyframe_id, int min_observations) const {
  int n = 0;
  for (LandmarkId lm_id : keyframe(keyframe_id).landmarks) {
    if (lm_id == kNoId) continue;
    const Landmark* lm = find_landmark(lm_id);
    if (lm != nullptr && observation_count(*lm) >= min_observations) ++n;
  }
  return n;
}

int Map::observation_count(const Landmark& lm) const {
  int n = 0;
  for (const auto& [kf_id, feature] : lm.observations) {
    n += keyframe(kf_id).features.u_right[static_cast<std::size_t>(feature)] >= 0 ? 2 : 1;
  }
  return n;
}

}  // namespace orslam::slam
