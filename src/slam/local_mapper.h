#pragma once
// Local mapping (ORB-SLAM's LocalMapping) for each new keyframe: culling of recent
// landmarks, new landmarks by triangulation with covisible keyframes, fusion of
// duplicates in the neighbourhood, local bundle adjustment, keyframe culling.
// The BA is split in prepare (map needed) / solve (no map) / apply (map needed) so
// that the threaded mode holds the map only while reading and writing it.
#include <vector>

#include "slam/bundle_adjustment.h"
#include "slam/frame.h"
#include "slam/map.h"
#include "slam/options.h"

namespace orslam::slam {

struct BaJob {
  BaProblem problem;
  BaOptions options;
  std::vector<KeyframeId> keyframes;  // per pose
  std::vector<LandmarkId> landmarks;  // per point
  std::vector<std::pair<LandmarkId, KeyframeId>> observation_ids;  // per observation
};

// Local BA over a keyframe and its covisible keyframes (others that see their landmarks
// are fixed); the keyframe is the job's first pose.
BaJob prepare_local_ba(const Map& map, KeyframeId keyframe, const FrameGeometry& g, const MappingOptions& options);
// Global BA over the whole map (the first keyframe fixed).
BaJob prepare_global_ba(const Map& map, const FrameGeometry& g, int iterations);
BaResult solve_ba(BaJob& job);
struct LocalBaOutcome {
  int held = 0;  // keyframes held at their poses
  // The BA would move the keyframe being mapped (the job's first pose) beyond the bound:
  // nothing was solved for good; the keyframe is to be left out of the map.
  bool keyframe_refused = false;
  CameraPoseChange keyframe_change;  // of the first solve, for the keyframe being mapped
};

// Local BA with a bound on how far it may move a keyframe (options.max_ba_shift_m /
// max_ba_shift_deg). When the first solve moves the keyframe being mapped beyond it, its
// tracked pose disagrees with the map: a wrong pose (tracking ran away while a person
// filled the view) that, held, would drag its neighbours by centimetres; the keyframe
// is refused. Otherwise the keyframe moved furthest beyond the bound is held at its pose
// and the BA solved again from the start (at most two keyframes held).
LocalBaOutcome solve_local_ba(BaJob& job, const MappingOptions& options, BaResult& result);
// Writes poses and points back (skipping what disappeared meanwhile) and erases outlier observations.
void apply_ba(Map& map, const BaJob& job, const BaResult& result, const FrameGeometry& g);

struct MappingStats {
  int culled_landmarks = 0;
  int triangulated = 0;
  int fused = 0;
  int culled_keyframes = 0;
  int held_keyframes = 0;  // local BA moves refused (solve_local_ba)
  int refused_keyframes = 0;  // keyframes left out: their pose disagreed with the map (solve_local_ba)
};

class LocalMapper {
 public:
  LocalMapper(const SlamOptions& options, const FrameGeometry& geometry);

  // Steps before the BA: recent landmark culling, triangulation, fusion, connections.
  void process_keyframe(Map& map, KeyframeId keyframe);
  // Keyframe culling after the BA; returns the keyframes erased.
  std::vector<KeyframeId> cull_keyframes(Map& map, KeyframeId keyframe);

  void count_held_keyframes(int held) { stats_.held_keyframes += held; }
  void count_refused_keyframe() { ++stats_.refused_keyframes; }
  const MappingStats& stats() const { return stats_; }

 private:
  void cull_landmarks(Map& map, KeyframeId keyframe);
  void triangulate(Map& map, KeyframeId keyframe);
  void fuse_neighbours(Map& map, KeyframeId keyframe);

  SlamOptions options_;
  FrameGeometry g_;
  std::vector<LandmarkId> recent_;
  MappingStats stats_;
};

}  // namespace orslam::slam
