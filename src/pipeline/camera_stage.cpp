#include "pipeline/camera_stage.h"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>

#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "io/images.h"
#include "segmentation/mask_refinement.h"
#include "segmentation/segmenter_config.h"

namespace orslam::pipeline {

namespace {

double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

// Decodes frames ahead of tracking on its own thread, through a bounded queue.
class FrameReader {
 public:
  FrameReader(const std::vector<RgbdFrame>& frames, int width, int height, bool with_labels)
      : thread_([this, &frames, width, height, with_labels] {
          for (std::size_t i = 0; i < frames.size(); ++i) {
            const auto start = std::chrono::steady_clock::now();
            slam::FrameInput in = load_slam_frame(frames[i], i, width, height, with_labels);
            const double ms = ms_since(start);
            std::unique_lock lock(mutex_);
            cv_.wait(lock, [this] { return queue_.size() < 4 || stop_; });
            if (stop_) return;
            queue_.emplace_back(std::move(in), ms);
            cv_.notify_all();
          }
        }) {}
  ~FrameReader() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }
  FrameReader(const FrameReader&) = delete;
  FrameReader& operator=(const FrameReader&) = delete;

  std::pair<slam::FrameInput, double> next() {
    std::unique_lock lock(mutex_);
    cv_.wait(lock, [this] { return !queue_.empty(); });
    auto item = std::move(queue_.front());
    queue_.pop_front();
    cv_.notify_all();
    return item;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<std::pair<slam::FrameInput, double>> queue_;
  bool stop_ = false;
  std::thread thread_;
};

bool needs_labels(const std::string& dynamic_mode) { return dynamic_mode.find("semantic") != std::string::npos; }

}  // namespace

const recon::Points& CameraResult::cloud() const {
  static const recon::Points kEmpty;
  return steps.empty() ? kEmpty : *steps.back().cloud;
}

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

CameraResult run_camera(const RigCameraStream& stream, const PipelineOptions& options, Segmenter& segmenter,
                        const std::function<void()>& step) {
  CameraResult result;
  result.name = stream.camera.name;
  const CameraIntrinsics& intrinsics = stream.camera.intrinsics;
  const int width = intrinsics.camera.width, height = intrinsics.camera.height;
  const cv::Size size(width, height);
  // Semantic dynamic rejection reads labels of every frame: the sequence's own when
  // the segmenter is the ground truth, otherwise the segmenter's (run on every frame).
  const bool semantic = needs_labels(options.slam.tracking.dynamic_mode);
  const bool labels_from_files = semantic && segmenter.name() == "ground-truth";
  const bool labels_from_segmenter = semantic && !labels_from_files;

  // SLAM over every frame.
  slam::SlamOptions slam_options = options.slam;
  if (options.sequential) slam_options.sequential = true;
  auto slam_start = std::chrono::steady_clock::now();
  slam::System system(slam_options, intrinsics);
  auto feed = [&](std::pair<slam::FrameInput, double> item) {
    result.read_ms.push_back(item.second);
    if (labels_from_segmenter && item.first.problem.empty()) {
      const RgbdFrame& f = stream.frames[item.first.index];
      item.first.labels = segmenter.segment(load_segmenter_input(f, segmenter.needs(), size));
      result.network_labels[item.first.index] = item.first.labels;
    }
    system.process(item.first);
    step();
  };
  if (slam_options.sequential) {
    for (std::size_t i = 0; i < stream.frames.size(); ++i) {
      const auto start = std::chrono::steady_clock::now();
      slam::FrameInput in = load_slam_frame(stream.frames[i], i, width, height, labels_from_files);
      feed({std::move(in), ms_since(start)});
    }
  } else {
    FrameReader reader(stream.frames, width, height, labels_from_files);
    for (std::size_t i = 0; i < stream.frames.size(); ++i) feed(reader.next());
  }
  system.finish();
  result.trajectory = system.trajectory();
  result.keyframes = system.keyframe_trajectory();
  std::sort(result.keyframes.begin(), result.keyframes.end(),
            [](const StampedPose& a, const StampedPose& b) { return a.timestamp < b.timestamp; });
  result.slam_stats = system.stats();
  result.slam_s = ms_since(slam_start) / 1000.0;

  // Semantic reconstruction at the keyframes (final keyframe poses, after BA and loops).
  const auto recon_start = std::chrono::steady_clock::now();
  std::map<double, std::size_t> index_of;
  for (std::size_t i = 0; i < stream.frames.size(); ++i) index_of[stream.frames[i].timestamp] = i;
  recon::SemanticMap map(intrinsics.camera, intrinsics.depth_scale, options.semantic_map);
  auto cloud = std::make_shared<const recon::Points>();
  for (const StampedPose& kf : result.keyframes) {
    const auto it = index_of.lower_bound(kf.timestamp - 1e-6);
    if (it == index_of.end() || std::abs(it->first - kf.timestamp) > 1e-4) continue;
    const std::size_t index = it->second;
    const RgbdFrame& frame = stream.frames[index];
    KeyframeStep s;
    s.frame_index = index;
    s.timestamp = kf.timestamp;
    s.world_from_cam = kf.pose;
    cv::Mat depth;
    try {
      depth = read_depth_image(frame.depth, width, height);
    } catch (const Error&) {
      continue;  // SLAM reported the frame; nothing to integrate
    }
    const auto seg_start = std::chrono::steady_clock::now();
    cv::Mat labels;
    if (const auto cached = result.network_labels.find(index); cached != result.network_labels.end()) {
      labels = cached->second;
    } else {
      labels = segmenter.segment(load_segmenter_input(frame, segmenter.needs(), size));
      result.network_labels[index] = labels;
    }
    const cv::Mat refined = refine_mask(labels, options.segmenter.refinement);
    const cv::Mat table = refined == kOrTable;
    s.segment_ms = ms_since(seg_start);
    s.update = map.integrate(depth, table, kf.pose);
    s.depth = depth;
    s.table_mask = table;
    if (s.update.frame_points > 0) cloud = std::make_shared<const recon::Points>(map.points());
    s.cloud = cloud;
    result.steps.push_back(std::move(s));
  }
  result.recon_s = ms_since(recon_start) / 1000.0;
  return result;
}

}  // namespace orslam::pipeline
