#pragma once
// One camera's share of `orslam run` (issue 8, DESIGN.md data flow): SLAM over
// every frame (a reader thread decodes ahead of tracking) and, at each keyframe as
// tracking makes it, segmentation -> mask refinement (opening) -> the camera's
// semantic map (Algorithm 1) with the tracked pose, on a worker thread (in the
// caller's thread when sequential). The map is thus live: it never waits for the end
// of the sequence. Runs on the caller's thread; the pipeline runs one per camera.
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "io/rig.h"
#include "io/run_length_mask.h"
#include "pipeline/pipeline_options.h"
#include "recon/semantic_map.h"
#include "segmentation/segmenter.h"
#include "slam/system.h"

namespace orslam::pipeline {

// The semantic map after one keyframe.
struct KeyframeStep {
  std::size_t frame_index = 0;
  double timestamp = 0.0;
  Pose world_from_cam = Pose::Identity();
  std::shared_ptr<const recon::Points> cloud;  // P_c after this keyframe, camera's SLAM world
  std::shared_ptr<const recon::Normals> normals;  // one per point of cloud
  std::size_t cloud_points = 0;  // cloud's size, also after release_fusion_data
  // world_from_cam: as tracked when the keyframe was made (the map corrects it by ICP).
  recon::KeyframeUpdate update;
  double segment_ms = 0.0;  // network + refinement
  bool crowded = false;     // people covered too much of the view: the map left it out
  // The keyframe's view, for the fusion's label evidence; the mask run-length packed, as
  // every step is kept for the run (a long run gathers thousands).
  cv::Mat depth;
  RunLengthMask table_mask;
};

// Lets go of what only a fusion takes of the step (cloud, normals, depth, table mask):
// the steps that no fusion will take again in a run that fuses as it goes (live_fusion.h).
void release_fusion_data(KeyframeStep& step);

struct CameraResult {
  std::string name;
  Trajectory trajectory;  // world_from_cam, every tracked frame
  Trajectory keyframes;
  slam::SlamStats slam_stats;
  std::size_t frames_read = 0;  // the stream's first frames_read frames: all unless stopped early
  std::vector<KeyframeStep> steps;  // every keyframe tracking made (SLAM may cull some later)
  // Frame index -> raw segmenter output, at keyframes and lost frames (packed: kept for the evaluation).
  std::map<std::size_t, RunLengthMask> network_labels;
  std::vector<double> read_ms;  // per frame, image decoding
  std::vector<double> latency_ms;  // live runs, per frame: from its arrival to its tracking result
  double slam_s = 0.0, recon_s = 0.0;
  // The final P_c without objects detached from the table (SemanticMap::table_points):
  // the camera's own masks and table.ply; empty when no keyframe had a table. The
  // fusion takes the steps' whole clouds.
  recon::Points table;
};

// Reads the images SLAM needs; a missing or broken file becomes the frame's problem.
slam::FrameInput load_slam_frame(const RgbdFrame& frame, std::uint64_t index, int width, int height,
                                 bool with_labels);

// The rig's clock in a live run: a frame arrives at start + (its timestamp - first_timestamp).
struct LiveClock {
  std::chrono::steady_clock::time_point start;
  double first_timestamp = 0.0;  // the rig's earliest frame
  std::chrono::steady_clock::time_point arrival(double timestamp) const {
    return start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                       std::chrono::duration<double>(timestamp - first_timestamp));
  }
};

// What a camera's threads report as they go, for a fusion that follows them (a live
// run's: live_fusion.h). Calls come from the camera's tracking thread and its keyframe
// worker, never two at once for one frame's keyframe: frame_done announces it first.
class CameraObserver {
 public:
  virtual ~CameraObserver() = default;
  // After each frame (tracking's thread): its pose when tracked, and whether it became a
  // keyframe, whose keyframe_done follows.
  virtual void frame_done(double timestamp, const std::optional<Pose>& world_from_cam, bool new_keyframe) = 0;
  // After each keyframe (the worker's thread): the step it added to the camera's map,
  // valid during the call; null when it added none (the frame could not be read or segmented).
  virtual void keyframe_done(double timestamp, const KeyframeStep* step) = 0;
  // The camera's frames are all tracked and its keyframes integrated.
  virtual void camera_done() = 0;
};

// step(): called once per frame tracked (for progress; may be called from this thread only).
// live: frames go to tracking no earlier than their arrival (nullptr: as fast as they decode).
// observer: told of every frame and keyframe as the camera goes (nullptr: none).
// stop_early: asked before each frame (empty: never); true ends the camera's frames there
// (CameraResult::frames_read) and it finishes as after its last frame.
CameraResult run_camera(const RigCameraStream& stream, const PipelineOptions& options, Segmenter& segmenter,
                        const std::function<void()>& step, const LiveClock* live = nullptr,
                        CameraObserver* observer = nullptr, const std::function<bool()>& stop_early = {});

}  // namespace orslam::pipeline
