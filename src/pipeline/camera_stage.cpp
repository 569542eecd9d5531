#include "pipeline/camera_stage.h"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>

#include <opencv2/imgproc.hpp>
#include <spdlog/spdlog.h>

#include "core/error.h"
#include "core/heap_reserve.h"
#include "core/prefetch_queue.h"
#include "core/thread_priority.h"
#include "dynamic/dynamic_labelling.h"
#include "io/images.h"
#include "pipeline/fusion_stage.h"
#include "segmentation/mask_refinement.h"
#include "segmentation/segmenter_config.h"

namespace orslam::pipeline {

namespace {

double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

// A decoded frame, its decoding time, and when it arrived (live runs; else when decoded).
struct ReadFrame {
  slam::FrameInput input;
  double read_ms = 0.0;
  std::chrono::steady_clock::time_point arrival;
};

}  // namespace

slam::FrameInput load_slam_frame(const RgbdFrame& f, std::uint64_t index, int width, int height, bool with_labels) {
  slam::FrameInput in;
  in.index = index;
  in.timestamp = f.timestamp;
  try {
    in.gray = read_gray_image(f.rgb, width, height);
  } catch (const Error& e) {
    in.problem = e.what();
    return in;
  }
  try {
    if (!f.depth.empty()) in.depth = read_depth_image(f.depth, width, height);
    if (!in.depth.empty() && cv::countNonZero(in.depth) == 0) in.depth.release();
    if (with_labels && !f.labels.empty()) in.labels = read_label_image(f.labels, width, height);
  } catch (const Error& e) {
    in.problem = e.what();
  }
  return in;
}

namespace {

// One camera's segmenter, used by the tracking thread (labels for semantic dynamic
// rejection) and by the keyframe worker: a network is not safe to run from two
// threads at once. A frame it cannot segment (an unreadable image, a label folder
// without that frame) gets no labels and a warning; the run goes on without them.
class SharedSegmenter {
 public:
  explicit SharedSegmenter(Segmenter& segmenter) : segmenter_(segmenter) {}
  cv::Mat segment(const RgbdFrame& frame, const cv::Size& size) {
    try {
      const SegmenterInput input = load_segmenter_input(frame, segmenter_.needs(), size);
      std::lock_guard lock(mutex_);
      return segmenter_.segment(input);
    } catch (const InputError& e) {
      spdlog::warn("frame {:.6f}: not segmented, no labels for it ({})", frame.timestamp, e.what());
      return {};
    }
  }

 private:
  Segmenter& segmenter_;
  std::mutex mutex_;
};

// A keyframe as tracking made it, for the semantic map.
struct NewKeyframe {
  std::size_t index = 0;
  Pose world_from_cam = Pose::Identity();
  cv::Mat labels;  // the segmenter's output when it already ran on this frame
  bool segmented = false;  // it did run (empty labels: it could not segment the frame)
  cv::Mat depth;   // as decoded for tracking (empty: read from the file)
};

// Segmentation, refinement and Algorithm 1 for one keyframe.
class KeyframeIntegrator {
 public:
  KeyframeIntegrator(const RigCameraStream& stream, const PipelineOptions& options, SharedSegmenter& segmenter,
                     CameraResult& result, CameraObserver* observer)
      : stream_(stream),
        options_(options),
        segmenter_(segmenter),
        result_(result),
        observer_(observer),
        map_(stream.camera.intrinsics.camera, stream.camera.intrinsics.depth_scale, options.semantic_map) {}

  // Integrates the keyframe and tells the observer what it added.
  void integrate(NewKeyframe kf) {
    const double timestamp = stream_.frames[kf.index].timestamp;
    const std::size_t steps = result_.steps.size();
    try {
      add_step(std::move(kf));
    } catch (...) {
      if (observer_) observer_->keyframe_done(timestamp, nullptr);
      throw;
    }
    if (observer_) observer_->keyframe_done(timestamp, result_.steps.size() > steps ? &result_.steps.back() : nullptr);
  }
  double recon_ms() const { return recon_ms_; }
  recon::Points table_points() const { return map_.table_points(); }

 private:
  void add_step(NewKeyframe kf) {
    const auto start = std::chrono::steady_clock::now();
    const PinholeCamera& camera = stream_.camera.intrinsics.camera;
    const RgbdFrame& frame = stream_.frames[kf.index];
    KeyframeStep s;
    s.frame_index = kf.index;
    s.timestamp = frame.timestamp;
    s.world_from_cam = kf.world_from_cam;
    s.depth = kf.depth;
    if (s.depth.empty()) {
      try {
        s.depth = read_depth_image(frame.depth, camera.width, camera.height);
      } catch (const Error&) {
        return;  // SLAM reported the frame; nothing to integrate
      }
    }
    const auto seg_start = std::chrono::steady_clock::now();
    if (kf.labels.empty() && !kf.segmented) kf.labels = segmenter_.segment(frame, cv::Size(camera.width, camera.height));
    if (kf.labels.empty()) return;  // not segmented (warned): no table mask to integrate
    const cv::Mat table_mask = refine_mask(kf.labels, options_.segmenter.refinement) == kOrTable;
    s.table_mask = RunLengthMask::pack(table_mask);
    s.segment_ms = ms_since(seg_start);
    const double person_fraction =
        static_cast<double>(cv::countNonZero(kf.labels == kHuman)) / static_cast<double>(kf.labels.total());
    s.crowded = person_fraction > options_.keyframe_max_person_fraction;
    if (s.crowded) {
      s.update.world_from_cam_refined = kf.world_from_cam;
    } else {
      s.update = map_.integrate(s.depth, table_mask, kf.world_from_cam);
    }
    // A new cloud where the map changed: voxels added, or voted out by a keyframe that
    // added none (a view whose mask holds no table pixel).
    if (s.update.frame_points > 0 || s.update.contradicted_removed > 0 || !cloud_) {
      cloud_ = std::make_shared<const recon::Points>(map_.points());
      normals_ = std::make_shared<const recon::Normals>(map_.normals());
    }
    s.cloud = cloud_;
    s.normals = normals_;
    s.cloud_points = cloud_->size();
    result_.network_labels[kf.index] = RunLengthMask::pack(kf.labels);
    result_.steps.push_back(std::move(s));
    // A run that fuses each keyframe as it comes (live_fusion.h, which keeps what it
    // still needs) fuses at the end only the last max_views_per_camera steps' views with
    // the last cloud: older steps keep only their figures (their data, about 1.2 MB a
    // step at 640 x 480, was 80% of a live run's growth: 105 MB a minute).
    if (options_.fuses_during_run()) {
      const std::size_t first_needed =  // of the final fusion's views (its time does not matter)
          evidence_steps(result_, 0.0, true, options_.fusion_max_views_per_camera).first;
      if (first_needed > 0) release_fusion_data(result_.steps[first_needed - 1]);
    }
    recon_ms_ += ms_since(start);
  }

  const RigCameraStream& stream_;
  const PipelineOptions& options_;
  SharedSegmenter& segmenter_;
  CameraResult& result_;
  CameraObserver* observer_;
  recon::SemanticMap map_;
  std::shared_ptr<const recon::Points> cloud_;
  std::shared_ptr<const recon::Normals> normals_;
  double recon_ms_ = 0.0;
};

// Runs the integrator on its own thread, in keyframe order.
class KeyframeWorker {
 public:
  // heap_bytes: resident heap kept for the updates (PipelineOptions::keyframe_worker_heap_mb),
  // topped up whenever the queue runs empty.
  KeyframeWorker(KeyframeIntegrator& integrator, std::size_t heap_bytes)
      : thread_([this, &integrator, heap_bytes] {
          prefault_thread_heap(heap_bytes);
          for (;;) {
            NewKeyframe kf;
            {
              std::unique_lock lock(mutex_);
              cv_.wait(lock, [this] { return !queue_.empty() || done_; });
              if (queue_.empty()) return;
              kf = std::move(queue_.front());
              queue_.pop_front();
            }
            try {
              integrator.integrate(std::move(kf));
            } catch (...) {
              std::lock_guard lock(mutex_);
              if (!error_) error_ = std::current_exception();
            }
            bool idle = false;
            {
              std::lock_guard lock(mutex_);
              idle = queue_.empty() && !done_;
            }
            if (idle) prefault_thread_heap(heap_bytes);
          }
        }) {}
  // Reached without finish() only while another error unwinds run_camera: that one is
  // reported, the worker's (if any) dropped, as a destructor must not throw.
  ~KeyframeWorker() {
    try {
      finish();
    } catch (...) {
    }
  }
  KeyframeWorker(const KeyframeWorker&) = delete;
  KeyframeWorker& operator=(const KeyframeWorker&) = delete;

  void push(NewKeyframe kf) {
    std::lock_guard lock(mutex_);
    queue_.push_back(std::move(kf));
    cv_.notify_all();
  }
  // Integrates what is queued, stops, and rethrows the first error.
  void finish() {
    {
      std::lock_guard lock(mutex_);
      done_ = true;
    }
    cv_.notify_all();
    if (thread_.joinable()) thread_.join();
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<NewKeyframe> queue_;
  bool done_ = false;
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace

void release_fusion_data(KeyframeStep& step) {
  step.cloud.reset();
  step.normals.reset();
  step.depth.release();
  step.table_mask = RunLengthMask();
}

CameraResult run_camera(const RigCameraStream& stream, const PipelineOptions& options, Segmenter& segmenter,
                        const std::function<void()>& step, const LiveClock* live, CameraObserver* observer,
                        const std::function<bool()>& stop_early) {
  CameraResult result;
  result.name = stream.camera.name;
  const CameraIntrinsics& intrinsics = stream.camera.intrinsics;
  const int width = intrinsics.camera.width, height = intrinsics.camera.height;
  const cv::Size size(width, height);
  // Semantic dynamic rejection reads labels: the sequence's own on every frame when
  // the segmenter is the ground truth, otherwise the segmenter's on each new keyframe
  // (and on every semantic_label_stride-th frame when that is set).
  const bool semantic = dynamic::uses_semantic(dynamic::parse_dynamic_mode(options.slam.tracking.dynamic_mode));
  const bool labels_from_files = semantic && segmenter.name() == "ground-truth";
  const bool labels_from_segmenter = semantic && !labels_from_files;

  // SLAM over every frame; each new keyframe goes to the semantic map as tracking
  // made it (threaded: on a worker thread, so tracking does not wait for it).
  slam::SlamOptions slam_options = options.slam;
  if (options.sequential) slam_options.sequential = true;
  slam_options.mapping.thread_priority = lower_of(slam_options.mapping.thread_priority, options.background_priority);
  auto slam_start = std::chrono::steady_clock::now();
  slam::System system(slam_options, intrinsics, stream.camera.name);
  SharedSegmenter shared_segmenter(segmenter);
  KeyframeIntegrator integrator(stream, options, shared_segmenter, result, observer);
  std::optional<KeyframeWorker> worker;
  if (!slam_options.sequential) worker.emplace(integrator, static_cast<std::size_t>(options.keyframe_worker_heap_mb) << 20);
  // After the worker's thread exists (it keeps this thread's priority); the frame reader,
  // made below, starts at the lowered one.
  if (!slam_options.sequential && !live) lower_this_thread_priority(options.background_priority);
  const auto stride = static_cast<std::uint64_t>(options.semantic_label_stride);
  std::map<std::size_t, RunLengthMask> lost_labels;  // this thread's; the worker writes network_labels
  auto feed = [&](ReadFrame item) {
    result.read_ms.push_back(item.read_ms);
    item.input.make_keyframe = options.final_keyframe && item.input.index + 1 == stream.frames.size();
    cv::Mat keyframe_labels;  // the network's labels when SLAM asked for them (a new keyframe)
    bool segmented = false;   // the segmenter ran on this frame (once is enough, also when it failed)
    if (labels_from_segmenter && item.input.problem.empty()) {
      const RgbdFrame& f = stream.frames[item.input.index];
      if (stride > 0 && item.input.index % stride == 0) {
        item.input.labels = shared_segmenter.segment(f, size);
        segmented = true;
      } else {
        item.input.keyframe_labels = [&] {
          segmented = true;
          return keyframe_labels = shared_segmenter.segment(f, size);
        };
      }
    }
    const slam::FrameRecord& record = system.process(item.input);
    if (live) result.latency_ms.push_back(ms_since(item.arrival));
    if (!record.tracked) {
      // Lost: without a pose the map cannot be reprojected, so the frame's own
      // segmentation is the mask the pipeline hands on (evaluation.cpp) — also where its
      // colour or depth image could not be read: the network reads the IR image.
      cv::Mat labels = item.input.labels;
      if (labels.empty() && !segmented) labels = shared_segmenter.segment(stream.frames[item.input.index], size);
      if (!labels.empty()) lost_labels[static_cast<std::size_t>(item.input.index)] = RunLengthMask::pack(labels);
    }
    const bool new_keyframe = record.tracked && record.new_keyframe;
    if (observer) {
      observer->frame_done(item.input.timestamp, record.tracked ? std::optional<Pose>(record.world_from_cam) : std::nullopt,
                           new_keyframe);
    }
    if (new_keyframe) {
      if (!item.input.labels.empty()) keyframe_labels = item.input.labels;
      NewKeyframe kf{static_cast<std::size_t>(item.input.index), record.world_from_cam,
                     labels_from_segmenter ? keyframe_labels : cv::Mat(), segmented, item.input.depth};
      if (worker) {
        worker->push(std::move(kf));
      } else {
        integrator.integrate(std::move(kf));
      }
    }
    step();
  };
  const auto stopping = [&] { return stop_early && stop_early(); };
  std::size_t& read = result.frames_read;
  if (slam_options.sequential) {
    for (; read < stream.frames.size() && !stopping(); ++read) {
      const std::size_t i = read;
      const auto start = std::chrono::steady_clock::now();
      slam::FrameInput in = load_slam_frame(stream.frames[i], i, width, height, labels_from_files);
      const double read_ms = ms_since(start);
      feed({std::move(in), read_ms, std::chrono::steady_clock::now()});
    }
  } else {
    // Frames decode ahead of tracking; in a live run a decoded frame waits for its
    // arrival time before tracking may take it.
    PrefetchQueue<ReadFrame> reader(stream.frames.size(), [&](std::size_t i) {
      const auto start = std::chrono::steady_clock::now();
      ReadFrame frame{load_slam_frame(stream.frames[i], i, width, height, labels_from_files), ms_since(start), {}};
      if (live) std::this_thread::sleep_until(live->arrival(stream.frames[i].timestamp));
      frame.arrival = live ? live->arrival(stream.frames[i].timestamp) : std::chrono::steady_clock::now();
      return frame;
    });
    for (; read < stream.frames.size() && !stopping(); ++read) feed(reader.next());
  }
  system.finish();
  if (worker) worker->finish();
  if (observer) observer->camera_done();
  result.network_labels.merge(lost_labels);
  result.trajectory = system.trajectory();
  result.keyframes = system.keyframe_trajectory();
  std::sort(result.keyframes.begin(), result.keyframes.end(),
            [](const StampedPose& a, const StampedPose& b) { return a.timestamp < b.timestamp; });
  result.slam_stats = system.stats();
  result.slam_s = ms_since(slam_start) / 1000.0;
  result.recon_s = integrator.recon_ms() / 1000.0;
  result.table = integrator.table_points();
  return result;
}

}  // namespace orslam::pipeline
