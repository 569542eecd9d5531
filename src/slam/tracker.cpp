#include "slam/tracker.h"

#include <algorithm>
#include <cmath>
#include <unordered_set>

#include <fmt/format.h>
#include <opencv2/calib3d.hpp>

#include "slam/matcher.h"
#include "slam/new_view.h"

namespace orslam::slam {
namespace {

// A keyframe of the frame as tracked: its features, pose, person flags and BoW index
// (no landmarks yet; the map assigns the id).
Keyframe keyframe_of(const Frame& frame) {
  Keyframe kf;
  kf.frame_index = frame.index;
  kf.timestamp = frame.timestamp;
  kf.features = frame.features;
  kf.cam_from_world = frame.cam_from_world;
  kf.excluded = frame.on_person;
  kf.bow = frame.bow;
  kf.bow_features = frame.bow_features;
  return kf;
}

}  // namespace

Tracker::Tracker(const SlamOptions& options, const FrameGeometry& geometry) : options_(options), g_(geometry) {
  intrinsics_ = {g_.camera.fx, g_.camera.fy, g_.camera.cx, g_.camera.cy, g_.bf};
}

TrackOutcome Tracker::track(Frame& frame, Map& map, std::size_t mapping_queue) {
  TrackOutcome out;
  frame.reset_matches();
  last_dynamic_rejected_ = 0;
  if (state_ == TrackingState::not_initialized) {
    if (!initialize(frame, map)) {
      out.note = "not enough features with depth to initialize";
      return out;
    }
    out.tracked = out.initialized_map = true;
    out.new_keyframe = reference_;
    out.inliers = frame.tracked_count();
    return out;
  }
  if (last_ && frame.timestamp - last_->timestamp > options_.tracking.time_jump) {
    out.note = fmt::format("time jump of {:.3f} s: motion model dropped", frame.timestamp - last_->timestamp);
    velocity_.reset();
  }
  bool ok = false, rejected_jump = false;
  if (state_ == TrackingState::ok) {
    // Without a velocity (the frame after a relocalization, or after a time jump) the
    // last pose is the prediction: right after a relocalization the reference keyframe's
    // matches once took the OP camera 10 cm in one frame (dynamic seed 772).
    std::optional<Pose> last_pose, predicted;
    if (last_) {
      last_pose = corrected_last_pose(map);
      predicted = velocity_ ? *velocity_ * *last_pose : *last_pose;
    }
    const auto plausible = [&] {
      if (!predicted) return true;
      const double interval = frame.timestamp - last_->timestamp;
      return near_prediction(frame.cam_from_world, *predicted, interval) &&
             within_speed(frame.cam_from_world, *last_pose, interval);
    };
    const bool just_relocalized = relocalized_once_ && frame.index < last_relocalization_frame_ + 2;
    const bool can_predict = velocity_ && !just_relocalized;
    // The reference keyframe's descriptor matches first (see motion_model_matching), then
    // the projection search at the constant-velocity prediction: it still finds the last
    // frame's landmarks when the camera turns away from the reference faster than
    // keyframes are made. A step whose pose after local-map tracking lies far from the
    // prediction gives the next step its turn.
    enum class Step { motion_model, reference_keyframe };
    std::vector<Step> steps{Step::reference_keyframe};
    if (can_predict && options_.tracking.motion_model_matching) steps.insert(steps.begin(), Step::motion_model);
    else if (can_predict) steps.push_back(Step::motion_model);
    for (const Step step : steps) {
      const bool matched = step == Step::motion_model ? track_motion_model(frame, map) : track_reference_keyframe(frame, map);
      if (!matched) continue;
      ok = track_local_map(frame, map);
      if (!ok || plausible()) break;
      ok = false;
      rejected_jump = true;
    }
  } else {
    ok = relocalize(frame, map);
    if (ok) {
      out.relocalized = true;
      last_relocalization_frame_ = frame.index;
      relocalized_once_ = true;
    }
    if (ok) ok = track_local_map(frame, map);
  }
  commit_sightings(map);
  out.dynamic_rejected = last_dynamic_rejected_;
  if (!ok) {
    if (state_ == TrackingState::ok && last_) lost_from_.emplace(corrected_last_pose(map), last_->timestamp);
    state_ = TrackingState::lost;
    velocity_.reset();
    if (out.note.empty()) {
      out.note = frame.features.size() < 50 ? "too few features (black or blank image?)"
                 : rejected_jump          ? "tracking lost (the matched pose was far from the motion prediction)"
                                          : "tracking lost";
    }
    frame.reset_matches();
    last_.reset();
    return out;
  }
  state_ = TrackingState::ok;
  out.tracked = true;
  out.inliers = matches_inliers_;
  if (last_) velocity_ = frame.cam_from_world * last_->cam_from_world.inverse();
  if (need_keyframe(frame, map, mapping_queue)) {
    if (keyframe_labeller_) keyframe_labeller_(frame, map);
    out.new_keyframe = create_keyframe(frame, map);
  }
  // Outliers leave the frame before it becomes the last frame.
  for (std::size_t i = 0; i < frame.landmarks.size(); ++i) {
    if (frame.outlier[i]) frame.landmarks[i] = kNoId;
  }
  last_ = frame;
  last_reference_ = reference_;
  last_reference_from_cam_ = map.keyframe(reference_).cam_from_world * frame.cam_from_world.inverse();
  return out;
}

bool Tracker::near_prediction(const Pose& cam_from_world, const Pose& predicted, double frame_interval) const {
  const double intervals = std::max(1.0, frame_interval * 30.0);
  const CameraPoseChange error = camera_pose_change(cam_from_world, predicted);
  return error.centre_distance <= options_.tracking.max_prediction_error_m * intervals &&
         error.angle * 180.0 / M_PI <= options_.tracking.max_prediction_error_deg * intervals;
}

bool Tracker::within_speed(const Pose& cam_from_world, const Pose& last, double interval) const {
  if (options_.tracking.max_speed <= 0.0) return true;
  const double distance = camera_pose_change(cam_from_world, last).centre_distance;
  return distance <= options_.tracking.max_speed * std::max(interval, 1.0 / 30.0);
}

bool Tracker::initialize(Frame& frame, Map& map) {
  int with_depth = 0;
  for (float d : frame.features.depth) with_depth += d > 0 ? 1 : 0;
  if (with_depth < options_.min_init_features(g_.camera.width, g_.camera.height)) return false;
  frame.cam_from_world = Pose::Identity();
  if (keyframe_labeller_) keyframe_labeller_(frame, map);
  Keyframe kf = keyframe_of(frame);
  kf.fixed = true;
  const KeyframeId id = map.add_keyframe(std::move(kf));
  create_depth_landmarks(map, id, g_, std::numeric_limits<int>::max(), frame.dynamic);
  frame.landmarks = map.keyframe(id).landmarks;
  reference_ = id;
  last_keyframe_frame_ = frame.index;
  state_ = TrackingState::ok;
  local_keyframes_ = {id};
  last_ = frame;
  last_reference_ = id;
  matches_inliers_ = frame.tracked_count();
  return true;
}

int create_depth_landmarks(Map& map, KeyframeId keyframe_id, const FrameGeometry& g, int max_far,
                           const std::vector<char>& skip) {
  Keyframe& kf = map.keyframe(keyframe_id);
  std::vector<std::pair<float, int>> by_depth;
  for (std::size_t i = 0; i < kf.features.size(); ++i) {
    if (kf.features.depth[i] > 0 && (skip.empty() || !skip[i])) by_depth.emplace_back(kf.features.depth[i], static_cast<int>(i));
  }
  std::sort(by_depth.begin(), by_depth.end());
  const Pose world_from_cam = kf.world_from_cam();
  int made = 0, considered = 0;
  for (const auto& [depth, i] : by_depth) {
    const auto ui = static_cast<std::size_t>(i);
    const LandmarkId existing = map.keyframe(keyframe_id).landmarks[ui];
    if (existing == kNoId || !map.has_landmark(existing)) {
      const LandmarkId lm = map.add_landmark(world_from_cam * kf.features.back_project(g, ui), keyframe_id);
      map.add_observation(lm, keyframe_id, i);
      map.update_landmark(lm, g);
      ++made;
    }
    ++considered;
    if (depth > g.close_depth && considered > max_far) break;
  }
  return made;
}

int Tracker::classify_dynamic(Frame& frame, const Map& map) {
  std::fill(frame.dynamic.begin(), frame.dynamic.end(), 0);
  last_dynamic_rejected_ = dynamic_ ? dynamic_(frame, map) : 0;
  return last_dynamic_rejected_;
}

int Tracker::optimize_frame(Frame& frame, const Map& map) {
  std::vector<PoseObservation> obs;
  std::vector<std::size_t> feature_of;
  for (std::size_t i = 0; i < frame.landmarks.size(); ++i) {
    frame.outlier[i] = 0;
    if (frame.landmarks[i] == kNoId || frame.dynamic[i]) continue;
    const Landmark* lm = map.find_landmark(frame.landmarks[i]);
    if (lm == nullptr) {
      frame.landmarks[i] = kNoId;
      continue;
    }
    obs.push_back({lm->position, frame.features.points[i], frame.features.u_right[i],
                   g_.inv_sigma2[static_cast<std::size_t>(frame.features.level(i))]});
    feature_of.push_back(i);
  }
  if (obs.size() < 10) return 0;
  const PoseOptimizerResult r = optimize_pose(intrinsics_, frame.cam_from_world, obs);
  frame.cam_from_world = r.cam_from_world;
  for (std::size_t k = 0; k < obs.size(); ++k) frame.outlier[feature_of[k]] = r.inlier[k] ? 0 : 1;
  return r.inliers;
}

int Tracker::discard_outliers(Frame& frame, const Map& map) {
  int kept = 0;
  for (std::size_t i = 0; i < frame.landmarks.size(); ++i) {
    if (frame.landmarks[i] == kNoId) continue;
    if (frame.outlier[i]) {
      frame.landmarks[i] = kNoId;
      frame.outlier[i] = 0;
    } else if (!frame.dynamic[i] && map.has_landmark(frame.landmarks[i])) {
      ++kept;
    }
  }
  return kept;
}

bool Tracker::track_motion_model(Frame& frame, Map& map) {
  on_map_corrected(map);  // the last frame follows its reference keyframe (ORB-SLAM's UpdateLastFrame)
  frame.cam_from_world = *velocity_ * last_->cam_from_world;
  frame.reset_matches();
  int matches = search_last_frame(frame, *last_, map, g_, options_.tracking.motion_radius);
  if (matches < 20) {
    frame.reset_matches();
    matches = search_last_frame(frame, *last_, map, g_, 2.0 * options_.tracking.motion_radius);
  }
  if (matches < 20) return false;
  optimize_frame(frame, map);
  return discard_outliers(frame, map) >= 10;
}

void Tracker::index_features(Frame& frame) const {
  if (indexer_ && frame.bow_features.empty() && frame.features.size() > 0) indexer_(frame);
}

bool Tracker::track_reference_keyframe(Frame& frame, Map& map) {
  const Keyframe* ref = map.find_keyframe(reference_);
  if (ref == nullptr || !last_) return false;
  index_features(frame);
  frame.reset_matches();
  if (match_keyframe(frame, *ref, map, 0.7) < 15) return false;
  frame.cam_from_world = last_->cam_from_world;
  optimize_frame(frame, map);
  return discard_outliers(frame, map) >= 10;
}

bool Tracker::relocalize(Frame& frame, Map& map) {
  if (frame.features.size() < 50) return false;
  index_features(frame);
  std::vector<KeyframeId> candidates;
  if (candidates_) {
    candidates = candidates_(frame, map);
  } else {
    // Without place recognition: the most recent keyframes.
    for (auto it = map.keyframes().rbegin(); it != map.keyframes().rend() && candidates.size() < 20; ++it) {
      candidates.push_back(it->first);
    }
  }
  const cv::Matx33d K(g_.camera.fx, 0, g_.camera.cx, 0, g_.camera.fy, g_.camera.cy, 0, 0, 1);
  for (KeyframeId kf_id : candidates) {
    const Keyframe* kf = map.find_keyframe(kf_id);
    if (kf == nullptr) continue;
    frame.reset_matches();
    if (match_keyframe(frame, *kf, map, 0.75) < 15) continue;
    std::vector<cv::Point3f> object;
    std::vector<cv::Point2f> image;
    std::vector<std::size_t> feature_of;
    for (std::size_t i = 0; i < frame.landmarks.size(); ++i) {
      if (frame.landmarks[i] == kNoId) continue;
      const Eigen::Vector3d& p = map.landmark(frame.landmarks[i]).position;
      object.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
      image.emplace_back(static_cast<float>(frame.features.points[i].x()), static_cast<float>(frame.features.points[i].y()));
      feature_of.push_back(i);
    }
    cv::Mat rvec, tvec;
    std::vector<int> inliers;
    if (!cv::solvePnPRansac(object, image, K, cv::noArray(), rvec, tvec, false, 300, 4.0f, 0.99, inliers,
                            cv::SOLVEPNP_EPNP) ||
        inliers.size() < 10) {
      continue;
    }
    cv::Mat r;
    cv::Rodrigues(rvec, r);
    Eigen::Matrix3d rotation;
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) rotation(a, b) = r.at<double>(a, b);
    }
    frame.cam_from_world = make_pose(rotation, Eigen::Vector3d(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2)));
    std::vector<LandmarkId> kept(frame.landmarks.size(), kNoId);
    for (int k : inliers) kept[feature_of[static_cast<std::size_t>(k)]] = frame.landmarks[feature_of[static_cast<std::size_t>(k)]];
    frame.landmarks = kept;
    optimize_frame(frame, map);
    int good = discard_outliers(frame, map);
    if (good < 10) continue;
    if (good < options_.tracking.min_inliers_after_relocalization) {
      // Guided search with the candidate's neighbourhood.
      std::unordered_set<LandmarkId> have(frame.landmarks.begin(), frame.landmarks.end());
      std::vector<ProjectedLandmark> projected;
      std::vector<KeyframeId> neighbourhood = map.best_covisible(kf_id, 10);
      neighbourhood.push_back(kf_id);
      for (KeyframeId n : neighbourhood) {
        for (LandmarkId lm_id : map.keyframe(n).landmarks) {
          if (lm_id == kNoId || have.contains(lm_id)) continue;
          have.insert(lm_id);
          ProjectedLandmark p;
          if (project_into_frame(map.landmark(lm_id), frame.cam_from_world, g_, p)) projected.push_back(p);
        }
      }
      search_local_landmarks(frame, projected, map, g_, 10.0 / 3.0);
      optimize_frame(frame, map);
      good = discard_outliers(frame, map);
    }
    const double since_lost = lost_from_ ? frame.timestamp - lost_from_->second : 0.0;
    const bool plausible = !lost_from_ || since_lost > options_.tracking.time_jump ||
                           (near_prediction(frame.cam_from_world, lost_from_->first, since_lost) &&
                            within_speed(frame.cam_from_world, lost_from_->first, since_lost));
    if (good >= options_.tracking.min_inliers_after_relocalization && plausible) {
      reference_ = kf_id;
      return true;
    }
  }
  frame.reset_matches();
  return false;
}

void Tracker::update_local_map(const Frame& frame, const Map& map) {
  std::map<KeyframeId, int> counter;
  for (LandmarkId lm_id : frame.landmarks) {
    if (lm_id == kNoId) continue;
    const Landmark* lm = map.find_landmark(lm_id);
    if (lm == nullptr) continue;
    for (const auto& [kf, feature] : lm->observations) counter[kf]++;
  }
  local_keyframes_.clear();
  std::unordered_set<KeyframeId> in_local;
  KeyframeId best = kNoId;
  int best_count = 0;
  for (const auto& [kf, count] : counter) {
    if (count > best_count) {
      best_count = count;
      best = kf;
    }
    local_keyframes_.push_back(kf);
    in_local.insert(kf);
  }
  // Neighbours, children and parent of the observing keyframes (ORB-SLAM's UpdateLocalKeyFrames).
  const std::size_t direct = local_keyframes_.size();
  for (std::size_t k = 0; k < direct; ++k) {
    if (local_keyframes_.size() >= static_cast<std::size_t>(options_.tracking.max_local_keyframes)) break;
    const Keyframe& kf = map.keyframe(local_keyframes_[k]);
    for (KeyframeId n : map.best_covisible(kf.id, 10)) {
      if (in_local.insert(n).second) {
        local_keyframes_.push_back(n);
        break;
      }
    }
    for (KeyframeId c : kf.children) {
      if (in_local.insert(c).second) {
        local_keyframes_.push_back(c);
        break;
      }
    }
    if (kf.parent != kNoId && in_local.insert(kf.parent).second) local_keyframes_.push_back(kf.parent);
  }
  if (best != kNoId) reference_ = best;
  local_landmarks_.clear();
  std::unordered_set<LandmarkId> seen;
  for (KeyframeId kf_id : local_keyframes_) {
    for (LandmarkId lm_id : map.keyframe(kf_id).landmarks) {
      if (lm_id != kNoId && seen.insert(lm_id).second) local_landmarks_.push_back(lm_id);
    }
  }
}

bool Tracker::track_local_map(Frame& frame, Map& map) {
  update_local_map(frame, map);
  sightings_visible_.clear();
  sightings_found_.clear();
  std::unordered_set<LandmarkId> matched;
  for (LandmarkId lm_id : frame.landmarks) {
    if (lm_id == kNoId || !map.has_landmark(lm_id)) continue;
    sightings_visible_.push_back(lm_id);
    matched.insert(lm_id);
  }
  std::vector<ProjectedLandmark> projected;
  for (LandmarkId lm_id : local_landmarks_) {
    if (matched.contains(lm_id)) continue;
    Landmark* lm = map.find_landmark(lm_id);
    if (lm == nullptr) continue;
    ProjectedLandmark p;
    if (project_into_frame(*lm, frame.cam_from_world, g_, p)) {
      sightings_visible_.push_back(lm_id);
      projected.push_back(p);
    }
  }
  const bool recent_reloc = relocalized_once_ && frame.index < last_relocalization_frame_ + 2;
  search_local_landmarks(frame, projected, map, g_, recent_reloc ? 5.0 : options_.tracking.local_radius);
  optimize_frame(frame, map);
  // Dynamic landmarks leave the optimization: the pose is re-estimated from the static ones.
  // A young map (landmarks seen by one or two keyframes) can look dynamic as a whole to the
  // CRF; when too few static matches would remain the frame keeps all of them but those
  // on people (the semantic rule is not a verdict of the CRF's: people move).
  if (classify_dynamic(frame, map) > 0) {
    // The semantic rule holds for the first solve's outliers too, which the classifier
    // skips: the second solve tests every match again.
    for (std::size_t i = 0; i < frame.landmarks.size(); ++i) {
      if (frame.landmarks[i] != kNoId && frame.on_person[i]) frame.dynamic[i] = 1;
    }
    int static_matches = 0;
    for (std::size_t i = 0; i < frame.landmarks.size(); ++i) {
      if (frame.landmarks[i] != kNoId && !frame.outlier[i] && !frame.dynamic[i]) ++static_matches;
    }
    if (static_matches < 2 * options_.tracking.min_inliers) {
      frame.dynamic = frame.on_person;
      last_dynamic_rejected_ = 0;
      for (std::size_t i = 0; i < frame.landmarks.size(); ++i) {
        last_dynamic_rejected_ += frame.landmarks[i] != kNoId && frame.on_person[i] ? 1 : 0;
      }
    }
    if (last_dynamic_rejected_ > 0) optimize_frame(frame, map);
  }
  matches_inliers_ = 0;
  for (std::size_t i = 0; i < frame.landmarks.size(); ++i) {
    if (frame.landmarks[i] == kNoId || frame.outlier[i] || frame.dynamic[i]) continue;
    if (map.has_landmark(frame.landmarks[i])) {
      sightings_found_.push_back(frame.landmarks[i]);
      ++matches_inliers_;
    }
  }
  const bool recently_relocalized =
      relocalized_once_ && frame.index < last_relocalization_frame_ + static_cast<std::uint64_t>(options_.tracking.keyframe_max_frames);
  if (recently_relocalized && matches_inliers_ < options_.tracking.min_inliers_after_relocalization) return false;
  return matches_inliers_ >= options_.tracking.min_inliers;
}

void Tracker::commit_sightings(Map& map) {
  for (LandmarkId lm_id : sightings_visible_) {
    if (Landmark* lm = map.find_landmark(lm_id)) lm->visible++;
  }
  for (LandmarkId lm_id : sightings_found_) {
    if (Landmark* lm = map.find_landmark(lm_id)) lm->found++;
  }
  sightings_visible_.clear();
  sightings_found_.clear();
}

bool Tracker::need_keyframe(const Frame& frame, const Map& map, std::size_t mapping_queue) const {
  const std::size_t n_kfs = map.keyframe_count();
  const auto max_frames = static_cast<std::uint64_t>(options_.tracking.keyframe_max_frames);
  if (relocalized_once_ && frame.index < last_relocalization_frame_ + max_frames && n_kfs > max_frames) return false;
  if (!map.has_keyframe(reference_)) return true;
  if (frame.make_keyframe && frame.index > last_keyframe_frame_ &&
      new_view_fraction(frame.depth, frame.cam_from_world, map.keyframes().rbegin()->second.cam_from_world, g_) >=
          options_.tracking.requested_keyframe_min_new_view) {
    return true;
  }
  const int min_obs = n_kfs <= 2 ? 2 : 3;
  const int ref_matches = map.tracked_landmarks(reference_, min_obs);
  int tracked_close = 0, untracked_close = 0;
  for (std::size_t i = 0; i < frame.features.size(); ++i) {
    const float d = frame.features.depth[i];
    if (d <= 0 || d >= g_.close_depth) continue;
    if (frame.landmarks[i] != kNoId && !frame.outlier[i]) {
      ++tracked_close;
    } else {
      ++untracked_close;
    }
  }
  const bool need_close = tracked_close < 100 && untracked_close > 70;
  const double ref_ratio = n_kfs < 2 ? 0.4 : 0.75;
  const bool idle = mapping_queue == 0;
  const bool c1a = frame.index >= last_keyframe_frame_ + max_frames;
  const bool c1b = idle;
  const bool c1c = matches_inliers_ < 0.25 * ref_matches || need_close;
  const bool c2 = (matches_inliers_ < ref_ratio * ref_matches || need_close) && matches_inliers_ > 15;
  if (!((c1a || c1b || c1c) && c2)) return false;
  return idle || mapping_queue < 3;
}

KeyframeId Tracker::create_keyframe(Frame& frame, Map& map) {
  const KeyframeId id = map.add_keyframe(keyframe_of(frame));
  std::vector<char> skip = frame.dynamic;  // on people too: the keyframe labeller saw to it
  for (std::size_t i = 0; i < skip.size(); ++i) skip[i] = skip[i] || frame.outlier[i];
  for (std::size_t i = 0; i < frame.landmarks.size(); ++i) {
    const LandmarkId lm = frame.landmarks[i];
    if (lm == kNoId || skip[i] || !map.has_landmark(lm)) continue;
    map.add_observation(lm, id, static_cast<int>(i));
    map.update_landmark(lm, g_);
  }
  create_depth_landmarks(map, id, g_, options_.mapping.max_new_depth_landmarks, skip);
  map.update_connections(id);
  const Keyframe& made = map.keyframe(id);
  for (std::size_t i = 0; i < frame.landmarks.size(); ++i) {
    if (frame.landmarks[i] == kNoId && made.landmarks[i] != kNoId) frame.landmarks[i] = made.landmarks[i];
  }
  reference_ = id;
  last_keyframe_frame_ = frame.index;
  return id;
}

Pose Tracker::corrected_last_pose(const Map& map) const {
  // The last frame keeps its pose relative to its reference keyframe.
  const Keyframe* ref = map.find_keyframe(last_reference_);
  if (ref == nullptr) return last_->cam_from_world;
  return (ref->world_from_cam() * last_reference_from_cam_).inverse();
}

void Tracker::on_map_corrected(const Map& map) {
  if (last_) last_->cam_from_world = corrected_last_pose(map);
}

}  // namespace orslam::slam
