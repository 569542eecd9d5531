#include "pipeline/live_fusion.h"

#include <algorithm>
#include <chrono>

#include <tbb/task_arena.h>

#include "core/thread_priority.h"

namespace orslam::pipeline {

// One camera's reports, into the shared state.
class LiveFusion::Feed : public CameraObserver {
 public:
  Feed(LiveFusion& fusion, std::size_t camera) : fusion_(fusion), camera_(camera) {}

  void frame_done(double timestamp, const std::optional<Pose>& world_from_cam, bool new_keyframe) override {
    std::lock_guard lock(fusion_.mutex_);
    if (world_from_cam) fusion_.cameras_[camera_].trajectory.push_back({timestamp, *world_from_cam});
    Progress& progress = fusion_.progress_[camera_];
    progress.tracked_until = timestamp;
    if (new_keyframe) progress.announced.push_back(timestamp);
    fusion_.changed_.notify_all();
  }

  void keyframe_done(double timestamp, const KeyframeStep* step) override {
    std::lock_guard lock(fusion_.mutex_);
    std::deque<double>& announced = fusion_.progress_[camera_].announced;
    if (const auto it = std::find(announced.begin(), announced.end(), timestamp); it != announced.end()) announced.erase(it);
    if (step) {
      fusion_.cameras_[camera_].steps.push_back(*step);
      ++fusion_.keyframes_seen_;
      if (fusion_.keyframes_seen_ % static_cast<std::size_t>(fusion_.options_.fusion_every_keyframes) == 0) {
        auto& queue = fusion_.queue_;  // in time order
        const auto later = std::find_if(queue.begin(), queue.end(), [&](const Pending& p) { return p.timestamp > step->timestamp; });
        queue.insert(later, {camera_, step->timestamp});
      }
    }
    fusion_.changed_.notify_all();
  }

  void camera_done() override {
    std::lock_guard lock(fusion_.mutex_);
    fusion_.progress_[camera_].done = true;
    fusion_.progress_[camera_].announced.clear();
    fusion_.changed_.notify_all();
  }

 private:
  LiveFusion& fusion_;
  std::size_t camera_;
};

LiveFusion::LiveFusion(const RigSequence& sequence, const RigExtrinsics& calibration, const PipelineOptions& options,
                       const LiveClock* clock, std::function<void(const FusionStep&)> fused)
    : sequence_(sequence), calibration_(calibration), options_(options), clock_(clock), on_fused_(std::move(fused)) {
  for (std::size_t c = 0; c < sequence.streams.size(); ++c) {
    feeds_.push_back(std::make_unique<Feed>(*this, c));
    cameras_.emplace_back().name = sequence.streams[c].camera.name;
  }
  progress_.resize(sequence.streams.size());
  thread_ = std::thread([this] { run(); });
}

CameraObserver& LiveFusion::camera(std::size_t c) { return *feeds_.at(c); }

bool LiveFusion::ready(const Pending& keyframe) const {
  return std::all_of(progress_.begin(), progress_.end(), [&](const Progress& p) {
    const bool tracked_past = p.done || p.tracked_until >= keyframe.timestamp;
    const bool integrated = p.announced.empty() || p.announced.front() > keyframe.timestamp;
    return tracked_past && integrated;
  });
}

void LiveFusion::forget_before(double t) {
  const int views = options_.fusion_max_views_per_camera;
  for (CameraResult& camera : cameras_) {
    // A fusion at t' >= t takes each camera's last `views` steps up to t' (evidence_steps)...
    if (views > 0) {
      const auto first = static_cast<std::ptrdiff_t>(evidence_steps(camera, t, false, views).first);
      camera.steps.erase(camera.steps.begin(), camera.steps.begin() + first);
    }
    // ...and its pose interpolated between the tracked ones around t' (interpolate_pose):
    // the last one before t is the earliest it can need.
    Trajectory& poses = camera.trajectory;
    if (const std::size_t after = first_pose_from(poses, t); after > 0) {
      poses.erase(poses.begin(), poses.begin() + static_cast<std::ptrdiff_t>(after - 1));
    }
  }
}

void LiveFusion::run() {
  lower_this_thread_priority(options_.background_priority);
  // One core: the fusion's parallel loops stay on this thread, below tracking's priority.
  tbb::task_arena one_core(1);
  std::unique_lock lock(mutex_);
  for (;;) {
    // Readiness grows with time: when any keyframe is ready, the earliest is.
    changed_.wait(lock, [this] { return stop_ || (!queue_.empty() && ready(queue_.front())); });
    if (stop_) return;
    // The latest ready keyframe; the earlier ones would only give older tables (the
    // fusion fell behind, e.g. with four cameras on two cores).
    std::size_t latest = 0;
    while (latest + 1 < queue_.size() && ready(queue_[latest + 1])) ++latest;
    const Pending keyframe = queue_[latest];
    queue_.erase(queue_.begin(), queue_.begin() + static_cast<std::ptrdiff_t>(latest) + 1);
    // Every later fusion is at this keyframe's time or after it: the queue is in time
    // order, and no camera can still add a keyframe before it (ready). Over hours of a
    // live run, what the fusions no longer take would otherwise pile up.
    forget_before(keyframe.timestamp);
    const std::vector<CameraResult> cameras = cameras_;  // the state at the keyframe's time (and a little more)
    lock.unlock();
    FusionStep step;
    try {
      one_core.execute([&] { step = fuse_keyframe(sequence_, calibration_, cameras, options_, keyframe.camera, keyframe.timestamp); });
      if (clock_) {
        step.latency_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() -
                                                                    clock_->arrival(keyframe.timestamp))
                              .count();
      }
      if (on_fused_) on_fused_(step);
    } catch (...) {
      lock.lock();
      error_ = std::current_exception();  // for finish()
      return;
    }
    lock.lock();
    fused_.push_back(std::move(step));
  }
}

std::size_t LiveFusion::waiting() const {
  std::lock_guard lock(mutex_);
  return queue_.size();
}

std::vector<FusionStep> LiveFusion::finish() {
  stop();
  std::lock_guard lock(mutex_);
  if (error_) std::rethrow_exception(error_);
  return fused_;
}

void LiveFusion::stop() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
    changed_.notify_all();
  }
  if (thread_.joinable()) thread_.join();
}

LiveFusion::~LiveFusion() { stop(); }

}  // namespace orslam::pipeline
