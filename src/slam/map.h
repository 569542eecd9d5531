#pragma once
// The map: keyframes and landmarks owned here and referred to by id everywhere else
// (STYLE.md 7). Not thread-safe by itself: the System guards it with one mutex
// (see system.h for the ownership rules).
#include <map>
#include <set>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "bow/bow_vector.h"
#include "slam/frame.h"

namespace orslam::slam {

struct Keyframe {
  KeyframeId id = kNoId;
  std::uint64_t frame_index = 0;
  double timestamp = 0.0;
  FrameFeatures features;
  std::vector<LandmarkId> landmarks;  // per feature, kNoId when none
  // Per feature (or empty): on a person when the keyframe was made (semantic labels).
  // Local mapping neither triangulates nor fuses them. (Features the CRF rejected stay
  // free: later keyframes may show them static, and on TUM teddy excluding them too
  // cost 13% ATE.)
  std::vector<char> excluded;
  Pose cam_from_world = Pose::Identity();
  std::map<KeyframeId, int> covisibility;  // neighbour -> shared landmarks (>= threshold, or the best one)
  KeyframeId parent = kNoId;               // spanning tree
  std::set<KeyframeId> children;
  std::set<KeyframeId> loop_edges;
  bow::BowVector bow;             // bag-of-words vector, when a vocabulary is used
  bow::FeatureVector bow_features;  // vocabulary node -> feature indices
  bool fixed = false;                      // the first keyframe anchors the world
  bool mapped = false;                     // local mapping has processed it (threaded: it may still be queued)

  bool is_excluded(std::size_t feature) const { return !excluded.empty() && excluded[feature] != 0; }
  Pose world_from_cam() const { return cam_from_world.inverse(); }
  Eigen::Vector3d center() const { return cam_from_world.inverse().translation(); }
};

struct Landmark {
  LandmarkId id = kNoId;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // world
  std::map<KeyframeId, int> observations;              // keyframe -> feature index
  cv::Mat descriptor;                                  // 1 x 32, the most central of the observations
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();   // mean viewing direction
  double min_distance = 0.0, max_distance = 0.0;       // scale-invariance range
  KeyframeId reference = kNoId;
  KeyframeId first_keyframe = kNoId;
  int visible = 1, found = 1;  // tracking statistics for culling

  double found_ratio() const { return static_cast<double>(found) / static_cast<double>(visible); }
};

// Where an erased keyframe was relative to a surviving one (for the trajectory).
struct ErasedKeyframe {
  KeyframeId parent = kNoId;
  Pose parent_from_cam = Pose::Identity();
};

class Map {
 public:
  static constexpr int kCovisibilityThreshold = 15;

  KeyframeId add_keyframe(Keyframe keyframe);
  LandmarkId add_landmark(const Eigen::Vector3d& position, KeyframeId reference);

  bool has_keyframe(KeyframeId id) const { return keyframes_.contains(id); }
  bool has_landmark(LandmarkId id) const { return landmarks_.contains(id); }
  Keyframe& keyframe(KeyframeId id);
  const Keyframe& keyframe(KeyframeId id) const;
  Landmark& landmark(LandmarkId id);
  const Landmark& landmark(LandmarkId id) const;
  const Keyframe* find_keyframe(KeyframeId id) const;
  const Landmark* find_landmark(LandmarkId id) const;
  Landmark* find_landmark(LandmarkId id);

  const std::map<KeyframeId, Keyframe>& keyframes() const { return keyframes_; }
  const std::unordered_map<LandmarkId, Landmark>& landmarks() const { return landmarks_; }
  std::size_t keyframe_count() const { return keyframes_.size(); }
  std::size_t landmark_count() const { return landmarks_.size(); }

  // Observations keep both sides consistent.
  void add_observation(LandmarkId landmark, KeyframeId keyframe, int feature);
  // Erases the landmark when two or fewer observations remain.
  void erase_observation(LandmarkId landmark, KeyframeId keyframe);
  void erase_landmark(LandmarkId landmark);
  // Moves all observations of `from` to `into` and erases `from`.
  void replace_landmark(LandmarkId from, LandmarkId into);
  // Normal, distance range and descriptor from the observations.
  void update_landmark(LandmarkId landmark, const FrameGeometry& g);

  // Recomputes the covisibility of a keyframe (and its neighbours' entries) and
  // attaches it to the spanning tree on its first connection.
  void update_connections(KeyframeId keyframe);
  // Neighbours by decreasing weight (at most n; 0 = all), optionally with weight >= min_weight.
  std::vector<KeyframeId> best_covisible(KeyframeId keyframe, std::size_t n = 0, int min_weight = 0) const;
  // Removes a keyframe: observations, covisibility, spanning tree (children move to the
  // parent or their best remaining neighbour). The first keyframe is never erased.
  void erase_keyframe(KeyframeId keyframe);

  // Chains erased keyframes up to a live one: live_from_cam of `id`; id must have existed.
  KeyframeId resolve(KeyframeId id, Pose& live_from_cam) const;

  // ORB-SLAM's observation count: an observation with depth counts twice (it is a
  // stereo observation), one without counts once.
  int observation_count(const Landmark& landmark) const;

  // Landmarks of a keyframe with at least min_observations observations.
  int tracked_landmarks(KeyframeId keyframe, int min_observations) const;

 private:
  std::map<KeyframeId, Keyframe> keyframes_;
  std::unordered_map<LandmarkId, Landmark> landmarks_;
  std::unordered_map<KeyframeId, ErasedKeyframe> erased_;
  KeyframeId next_keyframe_id_ = 1;
  LandmarkId next_landmark_id_ = 1;
};

}  // namespace orslam::slam
