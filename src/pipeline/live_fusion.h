#pragma once
// The fusion of a live run (`orslam run --live`; `--fuse-during-run`: the same without
// the live pacing): each keyframe's fusion (Algorithm 2) and table geometry while the
// cameras run, on a thread of its own, instead of after they end: the table's pose in
// the robot-base frame that a moving robot navigates by.
// A keyframe at time t is fused once every camera has tracked past t and integrated
// its keyframes up to t, with the poses tracking gave the cameras then (a batch run's
// fusions take the final trajectories, after local BA and loop closing). The thread
// runs at options.background_priority on one core: tracking goes first. When it falls
// behind, it fuses the latest keyframe ready and skips the earlier ones: a robot
// wants the newest table, not every one.
#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "io/rig.h"
#include "pipeline/camera_stage.h"
#include "pipeline/fusion_stage.h"
#include "pipeline/pipeline_options.h"

namespace orslam::pipeline {

class LiveFusion {
 public:
  // sequence, calibration, options and clock must outlive the object. clock: a live
  // run's, for each fusion's latency from its keyframe's arrival (null: no latencies,
  // PipelineOptions::fuse_during_run). fused: called on the fusion's thread with each
  // keyframe it fused, as soon as it is (the run streams the tables to a file).
  LiveFusion(const RigSequence& sequence, const RigExtrinsics& calibration, const PipelineOptions& options,
             const LiveClock* clock, std::function<void(const FusionStep&)> fused = {});
  ~LiveFusion();  // as finish(), without the results
  LiveFusion(const LiveFusion&) = delete;
  LiveFusion& operator=(const LiveFusion&) = delete;

  // The observer for camera c (rig order), to hand to run_camera.
  CameraObserver& camera(std::size_t c);

  // Keyframes integrated and not fused yet.
  std::size_t waiting() const;

  // After the cameras' threads end: lets the fusion under way end and returns every
  // keyframe fused, in the order fused, each with its latency. The keyframes still
  // waiting are left to the run's final fusion, of every camera's final cloud. Rethrows
  // what stopped a fusion.
  std::vector<FusionStep> finish();

 private:
  class Feed;
  struct Pending {
    std::size_t camera;
    double timestamp;
  };
  // Per camera: how far tracking got and the keyframes it announced that are not integrated yet.
  struct Progress {
    double tracked_until = -std::numeric_limits<double>::infinity();
    std::deque<double> announced;
    bool done = false;
  };
  // Whether every camera has tracked past the keyframe and integrated its keyframes up to it.
  bool ready(const Pending& keyframe) const;
  // Drops the steps and poses that no fusion at time t or later takes (under mutex_).
  void forget_before(double t);
  void run();
  void stop();

  const RigSequence& sequence_;
  const RigExtrinsics& calibration_;
  const PipelineOptions& options_;
  const LiveClock* clock_;
  std::function<void(const FusionStep&)> on_fused_;
  std::vector<std::unique_ptr<Feed>> feeds_;
  // Per camera: its name, poses as tracked, integrated keyframes (those a fusion may still take).
  std::vector<CameraResult> cameras_;
  std::vector<Progress> progress_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Pending> queue_;          // keyframes to fuse, in time order
  std::size_t keyframes_seen_ = 0;     // for fusion_every_keyframes
  std::vector<FusionStep> fused_;
  std::exception_ptr error_;  // a fusion's: the thread stopped
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace orslam::pipeline
