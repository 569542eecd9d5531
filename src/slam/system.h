#pragma once
// The SLAM system: owns the map and runs tracking, local mapping and loop closing
// either in order on the caller's thread (sequential, deterministic) or as three
// stages (tracking on the caller's thread | local mapping | loop closing) joined by
// queues of keyframe ids. Loop closing runs after local mapping on the mapping thread.
//
// Ownership rules of the threaded mode: the Map belongs to the System and is only
// touched while holding map_mutex_ (one mutex, no per-object locks). Tracking holds
// it for one frame after feature extraction; local mapping for each step except the
// BA solve, which works on a copy (BaJob) and writes back under the lock; loop
// closing likewise for detection and correction. Stages exchange keyframe ids only.
#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/core.hpp>

#include "io/intrinsics.h"
#include "io/ply.h"
#include "io/trajectory.h"
#include "slam/frame.h"
#include "slam/local_mapper.h"
#include "slam/loop_consistency.h"
#include "slam/map.h"
#include "slam/dynamic_hook.h"
#include "slam/options.h"
#include "slam/place_recognition.h"
#include "slam/tracker.h"

namespace orslam::slam {

// Images at the camera's size; SLAM scales them to tracking.max_image_width itself.
struct FrameInput {
  std::uint64_t index = 0;
  double timestamp = 0.0;
  cv::Mat gray;    // CV_8UC1; empty when the image could not be read
  cv::Mat depth;   // CV_16UC1; empty when missing
  cv::Mat labels;  // optional CV_8UC1
  // Optional, for semantic dynamic modes without labels: called (once) only when the
  // frame becomes a keyframe, so that a network runs on keyframes alone; its labels keep
  // people out of the keyframe's new landmarks and observations.
  std::function<cv::Mat()> keyframe_labels;
  // Make the frame a keyframe when it is tracked and enough of its view is new since the
  // last keyframe (tracking.requested_keyframe_min_new_view), whatever tracking's own rules
  // say: orslam run's final_keyframe asks it of each camera's last frame.
  bool make_keyframe = false;
  std::string problem;  // why the input is bad (missing file, ...), empty when fine
};

struct FrameRecord {
  std::uint64_t index = 0;
  double timestamp = 0.0;
  bool tracked = false;
  KeyframeId reference = kNoId;
  Pose reference_from_cam = Pose::Identity();
  Pose world_from_cam = Pose::Identity();  // as tracked (before later BA and loop corrections)
  bool new_keyframe = false;               // this frame became a keyframe
  double tracking_ms = 0.0;      // wall clock: feature extraction + tracking
  double tracking_ms_cpu = 0.0;  // CPU time of the tracking thread for the same work
  int inliers = 0;
  int dynamic_rejected = 0;
  std::string note;
};

struct SlamStats {
  std::size_t frames = 0, tracked = 0, lost = 0;
  std::size_t keyframes = 0, landmarks = 0;
  int loops_closed = 0;
  int relocalizations = 0;
  double tracking_ms_median = 0, tracking_ms_p95 = 0, tracking_ms_max = 0;
  double tracking_cpu_ms_median = 0, tracking_cpu_ms_p95 = 0;  // CPU time of the tracking thread
  MappingStats mapping;
};

class System {
 public:
  // log_name (a rig camera's name) prefixes this system's log lines: "op: frame 238 ...".
  System(const SlamOptions& options, const CameraIntrinsics& intrinsics, std::string log_name = {});
  ~System();
  System(const System&) = delete;
  System& operator=(const System&) = delete;

  // Tracks one frame (and, sequentially, maps and closes loops). Never throws for bad
  // input: a bad frame is recorded as lost with the reason.
  const FrameRecord& process(const FrameInput& input);
  // Drains the queues and stops the threads; call before reading results.
  void finish();

  // world_from_cam of every tracked frame, corrected through its reference keyframe.
  Trajectory trajectory() const;
  std::vector<FrameRecord> records() const { return records_; }
  Trajectory keyframe_trajectory() const;
  PointCloudData landmark_cloud() const;
  SlamStats stats() const;

 private:
  void map_keyframe(KeyframeId id);  // local mapping of one keyframe (takes the lock per step)
  void mapping_loop();
  // Loop detection and correction for a mapped keyframe, then global BA (lock taken inside).
  void close_loops(KeyframeId id);
  // Images are tracked at this size (tracking.max_image_width).
  cv::Size tracking_size() const { return {geometry_.camera.width, geometry_.camera.height}; }

  SlamOptions options_;
  std::string log_prefix_;  // "<log_name>: " or empty
  features::OrbExtractor extractor_;
  FrameGeometry geometry_;
  Map map_;
  mutable std::mutex map_mutex_;
  Tracker tracker_;
  LocalMapper mapper_;
  std::unique_ptr<PlaceRecognition> places_;  // null without a vocabulary
  std::unique_ptr<DynamicRejector> dynamic_;  // null in dynamic mode none
  std::function<cv::Mat()> keyframe_labels_;  // the frame being tracked's FrameInput::keyframe_labels
  LoopConsistency loop_consistency_;
  int loops_closed_ = 0;
  KeyframeId last_loop_keyframe_ = kNoId;
  std::vector<FrameRecord> records_;
  int relocalizations_ = 0;

  // Queues of the threaded mode.
  std::mutex queue_mutex_;
  std::condition_variable queue_cv_;
  std::deque<KeyframeId> mapping_queue_;
  bool mapping_busy_ = false, stopping_ = false;
  std::optional<std::uint64_t> last_mapped_keyframe_frame_;  // sequential: the frame of the last keyframe mapped
  std::thread mapping_thread_;
  bool finished_ = false;
};

}  // namespace orslam::slam
