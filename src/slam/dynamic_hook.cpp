#include "slam/dynamic_hook.h"

#include <algorithm>
#include <limits>

#include "io/rig.h"

namespace orslam::slam {
namespace {
constexpr int kDynamicClasses[] = {kHuman};  // the label classes that move
}  // namespace

DynamicRejector::DynamicRejector(dynamic::DynamicMode mode, const FrameGeometry& geometry, int reference_gap)
    : mode_(mode), g_(geometry), reference_gap_(reference_gap) {}

int DynamicRejector::classify(Frame& frame, const Map& map) {
  std::vector<std::size_t> features;
  std::vector<dynamic::LandmarkCues> cues;
  std::vector<Eigen::Vector2d> reference;
  // The reference frame: the newest one at least reference_gap frames back, else the oldest.
  const std::unordered_map<LandmarkId, Eigen::Vector2d>* ref = nullptr;
  for (const auto& [index, pixels] : history_) {
    if (index + static_cast<std::uint64_t>(reference_gap_) <= frame.index || ref == nullptr) ref = &pixels;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::unordered_map<LandmarkId, Eigen::Vector2d> current;
  // Live keyframe ids, ascending (std::map order): beta_possible = live keyframes since the first one.
  std::vector<KeyframeId> keyframe_ids;
  keyframe_ids.reserve(map.keyframe_count());
  for (const auto& entry : map.keyframes()) keyframe_ids.push_back(entry.first);
  for (std::size_t i = 0; i < frame.landmarks.size(); ++i) {
    const Landmark* lm = frame.landmarks[i] == kNoId ? nullptr : map.find_landmark(frame.landmarks[i]);
    // Pose outliers are wrong matches and already out of the pose: they are no evidence either way.
    if (lm == nullptr || frame.outlier[i]) continue;
    dynamic::LandmarkCues c;
    double error = 0.0;
    int in_front = 0;  // the mean is over the observations that project (one behind its camera does not)
    for (const auto& [kf_id, f] : lm->observations) {
      const Keyframe& kf = map.keyframe(kf_id);
      const Eigen::Vector3d pc = kf.cam_from_world * lm->position;
      if (pc.z() <= 0) continue;
      const Eigen::Vector2d pred(g_.camera.fx * pc.x() / pc.z() + g_.camera.cx, g_.camera.fy * pc.y() / pc.z() + g_.camera.cy);
      const auto feature = static_cast<std::size_t>(f);
      error += (pred - kf.features.points[feature]).norm() / g_.scales[static_cast<std::size_t>(kf.features.level(feature))];
      ++in_front;
    }
    c.alpha = in_front == 0 ? 0.0 : error / in_front;
    c.beta = static_cast<int>(lm->observations.size());
    c.beta_possible = static_cast<int>(keyframe_ids.end() - std::lower_bound(keyframe_ids.begin(), keyframe_ids.end(),
                                                                           lm->first_keyframe));
    c.pixel = frame.features.points[i];
    c.scale = g_.scales[static_cast<std::size_t>(frame.features.level(i))];
    current[lm->id] = c.pixel;
    Eigen::Vector2d reference_pixel(nan, nan);
    if (ref != nullptr) {
      if (auto it = ref->find(lm->id); it != ref->end()) reference_pixel = it->second;
    }
    c.on_dynamic_class_before = on_human_.contains(lm->id);
    reference.push_back(reference_pixel);
    cues.push_back(c);
    features.push_back(i);
  }
  // Keep one entry per frame (classify may run more than once on a frame).
  if (!history_.empty() && history_.back().first == frame.index) history_.pop_back();
  history_.emplace_back(frame.index, std::move(current));
  while (history_.size() > static_cast<std::size_t>(reference_gap_ + 1)) history_.pop_front();

  const dynamic::FrameLabelling labelling = dynamic::label_frame(mode_, cues, reference, frame.labels, kDynamicClasses);
  if (dynamic::uses_semantic(mode_) && !frame.labels.empty()) remember_labels(frame, map);
  // Without labels the semantic verdicts are the remembered ones: they mark the features
  // on people as labels would, for the tracker's fallback that keeps only those out.
  if (dynamic::uses_semantic(mode_) && frame.labels.empty()) {
    for (std::size_t k = 0; k < features.size(); ++k) {
      if (cues[k].on_dynamic_class_before) frame.on_person[features[k]] = 1;
    }
  }
  int rejected = 0;
  for (std::size_t k = 0; k < features.size(); ++k) {
    frame.dynamic[features[k]] = labelling.is_dynamic[k];
    rejected += labelling.is_dynamic[k] ? 1 : 0;
  }
  return rejected;
}

void DynamicRejector::label_keyframe(Frame& frame, const Map& map) {
  remember_labels(frame, map);
  for (std::size_t i = 0; i < frame.landmarks.size(); ++i) {
    if (frame.landmarks[i] != kNoId && on_human_.contains(frame.landmarks[i])) frame.dynamic[i] = 1;
  }
}

void DynamicRejector::remember_labels(Frame& frame, const Map& map) {
  std::erase_if(on_human_, [&](LandmarkId id) { return !map.has_landmark(id); });
  for (std::size_t i = 0; i < frame.features.size(); ++i) {
    if (!dynamic::on_dynamic_class(frame.labels, frame.features.points[i], kDynamicClasses)) {
      if (frame.landmarks[i] != kNoId) on_human_.erase(frame.landmarks[i]);
      continue;
    }
    frame.on_person[i] = 1;
    if (frame.landmarks[i] == kNoId) {
      frame.dynamic[i] = 1;  // no landmark on a person (the keyframe made now skips it)
    } else if (!frame.outlier[i] && map.has_landmark(frame.landmarks[i])) {
      on_human_.insert(frame.landmarks[i]);
    }
  }
}

}  // namespace orslam::slam
