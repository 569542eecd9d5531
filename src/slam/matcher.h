#pragma once
// Data association between frames, keyframes and landmarks (ORB-SLAM's ORBmatcher):
// projection searches in a window around the predicted pixel, descriptor matching
// between a keyframe and a frame, epipolar search for triangulation, and fusion of
// duplicated landmarks.
#include <utility>
#include <vector>

#include "slam/frame.h"
#include "slam/map.h"

namespace orslam::slam {

// Projects the landmarks matched in `last` into `current` (whose cam_from_world is the
// prediction) and matches in a window of radius_px * scale. Returns the matches made.
int search_last_frame(Frame& current, const Frame& last, const Map& map, const FrameGeometry& g, double radius_px);

// A landmark that passes the frustum test of a frame: predicted pixel, level and
// viewing cosine (ORB-SLAM's isInFrustum).
struct ProjectedLandmark {
  LandmarkId id = kNoId;
  Eigen::Vector2d pixel;
  double u_right = -1.0;
  int level = 0;
  double view_cos = 1.0;
};
bool project_into_frame(const Landmark& lm, const Pose& cam_from_world, const FrameGeometry& g,
                        ProjectedLandmark& out);

// Local-map search: projected landmarks into the unmatched features of `current`.
int search_local_landmarks(Frame& current, const std::vector<ProjectedLandmark>& projected, const Map& map,
                           const FrameGeometry& g, double radius_factor);

// Descriptor matching of a keyframe's landmarks against the features of `current`
// (ratio test and rotation consistency); writes current.landmarks. When both have a
// direct index (bow_features), only descriptors under the same vocabulary node are
// compared (ORB-SLAM's SearchByBoW); otherwise all pairs.
int match_keyframe(Frame& current, const Keyframe& keyframe, const Map& map, double ratio);

// Feature pairs (index in a, index in b) of unmatched features consistent with the
// epipolar geometry of the two keyframes.
std::vector<std::pair<int, int>> search_for_triangulation(const Keyframe& a, const Keyframe& b, const FrameGeometry& g);

// Projects landmarks into a keyframe: adds observations or fuses duplicates (the one
// with fewer observations is replaced). Returns the number of fusions and additions.
int fuse_into_keyframe(Map& map, KeyframeId keyframe, const std::vector<LandmarkId>& landmarks, const FrameGeometry& g,
                       double radius_factor = 3.0);

}  // namespace orslam::slam
