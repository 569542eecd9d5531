#pragma once
// Tracking (ORB-SLAM2's Tracking for RGB-D, restructured): initialization from the
// first frame with enough depth, matching against the reference keyframe with the
// constant-velocity projection search as fallback (or first, motion_model_matching),
// local map tracking, refusal of a pose far from the constant-velocity prediction,
// relocalization when lost, and the keyframe decision. Works on a Map the caller lets
// it use (system.h).
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "slam/frame.h"
#include "slam/map.h"
#include "slam/options.h"
#include "slam/pose_optimizer.h"

namespace orslam::slam {

enum class TrackingState { not_initialized, ok, lost };

struct TrackOutcome {
  bool tracked = false;
  bool initialized_map = false;
  bool relocalized = false;
  KeyframeId new_keyframe = kNoId;
  int inliers = 0;
  int dynamic_rejected = 0;
  std::string note;  // why tracking failed, or what happened (time jump, no depth)
};

// Keyframes worth trying for relocalization of a frame, best first.
using CandidateSource = std::function<std::vector<KeyframeId>(const Frame&, const Map&)>;
// Fills a frame's BoW vector and direct index (vocabulary node -> feature indices), at
// the node depth of the keyframes' bow_features.
using FeatureIndexer = std::function<void(Frame& frame)>;
// Marks frame.dynamic for the matched features (dynamic landmark rejection hook).
using DynamicClassifier = std::function<int(Frame&, const Map&)>;

class Tracker {
 public:
  Tracker(const SlamOptions& options, const FrameGeometry& geometry);

  // mapping_queue: keyframes waiting for local mapping (0 when it is idle).
  TrackOutcome track(Frame& frame, Map& map, std::size_t mapping_queue);

  TrackingState state() const { return state_; }
  KeyframeId reference_keyframe() const { return reference_; }
  void set_candidate_source(CandidateSource source) { candidates_ = std::move(source); }
  // With an indexer, keyframe matching compares only descriptors under the same
  // vocabulary node (ORB-SLAM's SearchByBoW); without one, all pairs.
  void set_feature_indexer(FeatureIndexer indexer) { indexer_ = std::move(indexer); }
  void set_dynamic_classifier(DynamicClassifier classifier) { dynamic_ = std::move(classifier); }
  // Runs on a frame about to become a keyframe, before its landmarks are made (it may
  // set frame.dynamic to keep features out of them).
  void set_keyframe_labeller(std::function<void(Frame&, const Map&)> labeller) { keyframe_labeller_ = std::move(labeller); }
  // After a loop correction the last frame's pose is stale: predict from its reference keyframe.
  void on_map_corrected(const Map& map);

  const Intrinsics& intrinsics() const { return intrinsics_; }

 private:
  bool initialize(Frame& frame, Map& map);
  bool track_motion_model(Frame& frame, Map& map);
  bool track_reference_keyframe(Frame& frame, Map& map);
  bool relocalize(Frame& frame, Map& map);
  // Leaves its landmark statistics in sightings_ (commit_sightings adds them to the map):
  // a step refused after local-map tracking must not count the frame's landmarks twice.
  bool track_local_map(Frame& frame, Map& map);
  void commit_sightings(Map& map);
  // The last frame's pose after the map moved its reference keyframe (needs a last frame).
  Pose corrected_last_pose(const Map& map) const;
  // Whether a tracked pose is within max_prediction_error_* of the predicted pose.
  bool near_prediction(const Pose& cam_from_world, const Pose& predicted, double frame_interval) const;
  // Whether the camera moved from `last` no faster than tracking.max_speed (always, without a limit).
  bool within_speed(const Pose& cam_from_world, const Pose& last, double interval) const;
  // Pose-only optimization over the matched static features; marks outliers; returns inliers.
  int optimize_frame(Frame& frame, const Map& map);
  int discard_outliers(Frame& frame, const Map& map);
  void update_local_map(const Frame& frame, const Map& map);
  bool need_keyframe(const Frame& frame, const Map& map, std::size_t mapping_queue) const;
  KeyframeId create_keyframe(Frame& frame, Map& map);
  int classify_dynamic(Frame& frame, const Map& map);
  // Fills frame.bow and frame.bow_features once, when there is an indexer.
  void index_features(Frame& frame) const;

  SlamOptions options_;
  FrameGeometry g_;
  Intrinsics intrinsics_;
  TrackingState state_ = TrackingState::not_initialized;
  std::optional<Frame> last_;
  std::optional<Pose> velocity_;  // cam_from_last_cam
  // The last tracked pose before tracking was lost, and its time: a relocalization within
  // time_jump of it must lie within the prediction bound of it (near_prediction, over the
  // time since), as a camera on a robot does not jump. With a person filling the view,
  // relocalization once matched 48 cm away 5 frames later (OP camera, dynamic seed 344).
  std::optional<std::pair<Pose, double>> lost_from_;
  KeyframeId reference_ = kNoId;
  std::uint64_t last_keyframe_frame_ = 0;
  std::uint64_t last_relocalization_frame_ = 0;
  bool relocalized_once_ = false;
  int matches_inliers_ = 0;
  // The last local-map tracking's landmarks in view (visible) and matched as inliers (found).
  std::vector<LandmarkId> sightings_visible_, sightings_found_;
  std::vector<KeyframeId> local_keyframes_;
  std::vector<LandmarkId> local_landmarks_;
  CandidateSource candidates_;
  FeatureIndexer indexer_;
  DynamicClassifier dynamic_;
  std::function<void(Frame&, const Map&)> keyframe_labeller_;
  int last_dynamic_rejected_ = 0;
  KeyframeId last_reference_ = kNoId;
  Pose last_reference_from_cam_ = Pose::Identity();
};

// New landmarks from the keyframe's depth (close points first; ORB-SLAM2's
// CreateNewKeyFrame): returns how many were made.
int create_depth_landmarks(Map& map, KeyframeId keyframe, const FrameGeometry& g, int max_far, const std::vector<char>& skip);

}  // namespace orslam::slam
