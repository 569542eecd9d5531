#include "slam/system.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <unordered_map>
#include <unordered_set>

#include <opencv2/imgproc.hpp>
#include <spdlog/spdlog.h>

#include "core/error.h"
#include "core/percentile.h"
#include "core/thread_priority.h"
#include "slam/loop_closer.h"

namespace orslam::slam {
namespace {

FrameGeometry make_geometry(const SlamOptions& o, const CameraIntrinsics& intrinsics, const features::OrbExtractor& ex) {
  const double bf = o.tracking.bf * intrinsics.camera.width / 640.0;  // the virtual baseline in metres stays fixed
  const double close = o.tracking.close_depth_factor * bf / intrinsics.camera.fx;
  return FrameGeometry::make(intrinsics.camera, intrinsics.depth_scale, bf, close, ex);
}

// The camera SLAM works with: the input camera, scaled down to tracking.max_image_width.
CameraIntrinsics tracking_intrinsics(const SlamOptions& o, CameraIntrinsics intrinsics) {
  const int max_width = o.tracking.max_image_width;
  const PinholeCamera& camera = intrinsics.camera;
  if (max_width > 0 && camera.width > max_width) {
    const int height = static_cast<int>(std::lround(static_cast<double>(camera.height) * max_width / camera.width));
    intrinsics.camera = camera.scaled(max_width, height);
  }
  return intrinsics;
}

// img at `size`; nearest samples for depth and labels, which must not mix across edges.
cv::Mat at_size(const cv::Mat& img, const cv::Size& size, int interpolation) {
  if (img.empty() || img.size() == size) return img;
  cv::Mat out;
  cv::resize(img, out, size, 0.0, 0.0, interpolation);
  return out;
}

double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

// Keyframes and landmarks that tracking made while the global BA ran on its copy (threaded
// mode) are not in the job: they move with the correction of their nearest optimized
// ancestor in the spanning tree (ORB-SLAM's propagation after RunGlobalBundleAdjustment).
// `before` holds the job's poses before the solve.
void propagate_global_ba(Map& map, const BaJob& job, const std::vector<Pose>& before, const FrameGeometry& g) {
  std::unordered_map<KeyframeId, Pose> correction;  // world_new_from_world_old
  for (std::size_t p = 0; p < job.keyframes.size(); ++p) {
    if (const Keyframe* kf = map.find_keyframe(job.keyframes[p])) correction[kf->id] = kf->world_from_cam() * before[p];
  }
  const auto correction_of = [&](KeyframeId id) -> const Pose* {
    for (std::size_t steps = 0; id != kNoId && steps <= map.keyframe_count(); ++steps) {
      if (auto it = correction.find(id); it != correction.end()) return &it->second;
      const Keyframe* kf = map.find_keyframe(id);
      if (kf == nullptr) return nullptr;
      id = kf->parent;
    }
    return nullptr;
  };
  const std::unordered_set<LandmarkId> in_job(job.landmarks.begin(), job.landmarks.end());
  std::vector<LandmarkId> moved;
  for (const auto& [id, lm] : map.landmarks()) {
    if (in_job.contains(id)) continue;
    if (const Pose* c = correction_of(lm.reference)) {
      map.landmark(id).position = *c * lm.position;
      moved.push_back(id);
    }
  }
  std::vector<std::pair<KeyframeId, Pose>> keyframes;
  for (const auto& [id, kf] : map.keyframes()) {
    if (correction.contains(id)) continue;
    if (const Pose* c = correction_of(kf.parent)) keyframes.emplace_back(id, *c);
  }
  for (const auto& [id, c] : keyframes) map.keyframe(id).cam_from_world = map.keyframe(id).cam_from_world * c.inverse();
  for (LandmarkId id : moved) map.update_landmark(id, g);
}

}  // namespace

System::System(const SlamOptions& options, const CameraIntrinsics& intrinsics, std::string log_name)
    : options_(options),
      log_prefix_(log_name.empty() ? std::string{} : std::move(log_name) + ": "),
      extractor_(options.orb),
      geometry_(make_geometry(options, tracking_intrinsics(options, intrinsics), extractor_)),
      tracker_(options, geometry_),
      mapper_(options, geometry_),
      loop_consistency_(options.loop.consistency) {
  options_.validate();
  intrinsics.camera.validate();
  const dynamic::DynamicMode mode = dynamic::parse_dynamic_mode(options_.tracking.dynamic_mode);
  if (mode != dynamic::DynamicMode::none) {
    dynamic_ = std::make_unique<DynamicRejector>(mode, geometry_);
    tracker_.set_dynamic_classifier([this](Frame& frame, const Map& map) { return dynamic_->classify(frame, map); });
    if (dynamic::uses_semantic(mode)) {
      tracker_.set_keyframe_labeller([this](Frame& frame, const Map& map) {
        // A frame that came with labels was classified with them, but for the first
        // keyframe (nothing before it to classify against): labelling again changes nothing.
        if (frame.labels.empty() && keyframe_labels_) {
          frame.labels = at_size(keyframe_labels_(), tracking_size(), cv::INTER_NEAREST_EXACT);
        }
        if (!frame.labels.empty()) dynamic_->label_keyframe(frame, map);
      });
    }
  }
  const std::filesystem::path vocabulary =
      options_.loop.vocabulary.empty() ? default_vocabulary_path() : options_.loop.vocabulary;
  if (std::filesystem::exists(vocabulary)) {
    places_ = std::make_unique<PlaceRecognition>(bow::Vocabulary::load(vocabulary));
    tracker_.set_feature_indexer([this](Frame& frame) { places_->index(frame); });
    tracker_.set_candidate_source([this](const Frame& frame, const Map& map) {
      return places_->relocalization_candidates(frame, map);
    });
  } else if (!options_.loop.vocabulary.empty()) {
    throw ConfigError("loop.vocabulary: no file " + vocabulary.string());
  } else {
    spdlog::warn("{}no vocabulary at {}: no loop closing, relocalization by brute force", log_prefix_, vocabulary.string());
  }
  if (!options_.sequential) {
    mapping_thread_ = std::thread([this] {
      lower_this_thread_priority(options_.mapping.thread_priority);
      mapping_loop();
    });
  }
}

System::~System() { finish(); }

const FrameRecord& System::process(const FrameInput& input) {
  FrameRecord record;
  record.index = input.index;
  record.timestamp = input.timestamp;
  if (input.gray.empty()) {
    record.note = input.problem.empty() ? "no image" : input.problem;
    records_.push_back(record);
    spdlog::warn("{}frame {} ({:.6f}): {}", log_prefix_, input.index, input.timestamp, record.note);
    return records_.back();
  }
  const auto start = std::chrono::steady_clock::now();
  const double cpu_start = thread_cpu_ms();
  Frame frame;
  frame.index = input.index;
  frame.timestamp = input.timestamp;
  frame.make_keyframe = input.make_keyframe;
  const cv::Size size = tracking_size();
  frame.labels = at_size(input.labels, size, cv::INTER_NEAREST_EXACT);
  const cv::Mat depth = at_size(input.depth, size, cv::INTER_NEAREST_EXACT);
  frame.features = make_frame_features(at_size(input.gray, size, cv::INTER_AREA), depth, geometry_, extractor_);
  if (input.make_keyframe) frame.depth = depth;
  std::size_t queued = 0;
  if (options_.sequential) {
    // The last keyframe was mapped at once; tracking sees mapping busy as a threaded run would (options.h).
    const auto busy = static_cast<std::uint64_t>(options_.mapping.sequential_busy_frames);
    queued = last_mapped_keyframe_frame_ && input.index <= *last_mapped_keyframe_frame_ + busy ? 1 : 0;
  } else {
    std::lock_guard lock(queue_mutex_);
    queued = mapping_queue_.size() + (mapping_busy_ ? 1 : 0);
  }
  TrackOutcome outcome;
  {
    std::lock_guard lock(map_mutex_);
    keyframe_labels_ = input.keyframe_labels;
    outcome = tracker_.track(frame, map_, queued);
    keyframe_labels_ = nullptr;
    if (outcome.new_keyframe != kNoId && places_) places_->add(map_.keyframe(outcome.new_keyframe));
    if (outcome.tracked) {
      const KeyframeId ref = tracker_.reference_keyframe();
      record.reference = ref;
      record.reference_from_cam = map_.keyframe(ref).cam_from_world * frame.cam_from_world.inverse();
      record.world_from_cam = frame.cam_from_world.inverse();
    }
    record.new_keyframe = outcome.new_keyframe != kNoId;
  }
  record.tracking_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  record.tracking_ms_cpu = thread_cpu_ms() - cpu_start;
  record.tracked = outcome.tracked;
  record.inliers = outcome.inliers;
  record.dynamic_rejected = outcome.dynamic_rejected;
  record.note = outcome.note;
  if (input.depth.empty()) record.note += record.note.empty() ? "no depth" : "; no depth";
  if (!input.problem.empty()) record.note += (record.note.empty() ? "" : "; ") + input.problem;
  if (outcome.relocalized) {
    ++relocalizations_;
    spdlog::info("{}frame {} ({:.6f}): relocalized", log_prefix_, input.index, input.timestamp);
  }
  if (!outcome.tracked || !outcome.note.empty() || !input.problem.empty()) {
    spdlog::warn("{}frame {} ({:.6f}): {}", log_prefix_, input.index, input.timestamp, record.note);
  }
  records_.push_back(record);
  if (outcome.new_keyframe != kNoId && !outcome.initialized_map) {
    if (options_.sequential) {
      map_keyframe(outcome.new_keyframe);
      last_mapped_keyframe_frame_ = input.index;
    } else {
      std::lock_guard lock(queue_mutex_);
      mapping_queue_.push_back(outcome.new_keyframe);
      queue_cv_.notify_all();
    }
  }
  return records_.back();
}

void System::map_keyframe(KeyframeId id) {
  BaJob job;
  {
    std::lock_guard lock(map_mutex_);
    if (!map_.has_keyframe(id)) return;
    mapper_.process_keyframe(map_, id);
    job = prepare_local_ba(map_, id, geometry_, options_.mapping);
  }
  BaResult result;
  const LocalBaOutcome ba = solve_local_ba(job, options_.mapping, result);
  {
    std::lock_guard lock(map_mutex_);
    if (ba.keyframe_refused) {
      // Its landmarks go with it, unless other keyframes see them too.
      if (const Keyframe* kf = map_.find_keyframe(id)) {
        const std::uint64_t frame_index = kf->frame_index;
        const double timestamp = kf->timestamp;
        map_.erase_keyframe(id);  // which keeps a fixed or parentless keyframe
        if (map_.has_keyframe(id)) return;
        if (places_) places_->erase(id);
        mapper_.count_refused_keyframe();
        spdlog::info("{}keyframe of frame {} ({:.6f}) left out of the map: local BA would move it {:.0f} mm, {:.1f} deg "
                     "from its tracked pose",
                     log_prefix_, frame_index, timestamp, 1000.0 * ba.keyframe_change.centre_distance,
                     ba.keyframe_change.angle * 180.0 / M_PI);
      }
      return;
    }
    mapper_.count_held_keyframes(ba.held);
    apply_ba(map_, job, result, geometry_);
    if (map_.has_keyframe(id)) {
      for (KeyframeId culled : mapper_.cull_keyframes(map_, id)) {
        if (places_) places_->erase(culled);
      }
    }
  }
  if (places_ && options_.loop.enabled) close_loops(id);
}

void System::close_loops(KeyframeId id) {
  BaJob job;
  {
    std::lock_guard lock(map_mutex_);
    if (!map_.has_keyframe(id) || map_.keyframe_count() < static_cast<std::size_t>(options_.loop.min_keyframes)) return;
    if (last_loop_keyframe_ != kNoId && id < last_loop_keyframe_ + 10) return;
    bool closed = false;
    for (KeyframeId candidate : loop_consistency_.confirm(map_, places_->loop_candidates(map_, id, 10))) {
      const LoopClosure loop = close_loop(map_, id, candidate, geometry_, options_.loop);
      if (loop.closed) {
        spdlog::info("{}loop closed: keyframe {} with keyframe {} ({} landmark pairs)", log_prefix_, id, candidate, loop.inliers);
        closed = true;
        break;
      }
    }
    if (!closed) return;
    loop_consistency_.reset();
    ++loops_closed_;
    last_loop_keyframe_ = id;
    tracker_.on_map_corrected(map_);
    if (!options_.loop.global_ba) return;
    job = prepare_global_ba(map_, geometry_, 10);
  }
  // Global BA on a copy; keyframes and landmarks added meanwhile follow the correction.
  const std::vector<Pose> before = job.problem.cam_from_world;
  const BaResult result = solve_ba(job);
  std::lock_guard lock(map_mutex_);
  apply_ba(map_, job, result, geometry_);
  propagate_global_ba(map_, job, before, geometry_);
  tracker_.on_map_corrected(map_);
}

void System::mapping_loop() {
  while (true) {
    KeyframeId id = kNoId;
    {
      std::unique_lock lock(queue_mutex_);
      queue_cv_.wait(lock, [this] { return stopping_ || !mapping_queue_.empty(); });
      if (mapping_queue_.empty()) return;  // stopping and drained
      id = mapping_queue_.front();
      mapping_queue_.pop_front();
      mapping_busy_ = true;
    }
    map_keyframe(id);
    {
      std::lock_guard lock(queue_mutex_);
      mapping_busy_ = false;
    }
    queue_cv_.notify_all();
  }
}

void System::finish() {
  if (finished_) return;
  finished_ = true;
  if (mapping_thread_.joinable()) {
    {
      std::lock_guard lock(queue_mutex_);
      stopping_ = true;
    }
    queue_cv_.notify_all();
    mapping_thread_.join();
  }
}

Trajectory System::trajectory() const {
  std::lock_guard lock(map_mutex_);
  Trajectory out;
  for (const auto& r : records_) {
    if (!r.tracked) continue;
    Pose live_from_ref;
    const KeyframeId live = map_.resolve(r.reference, live_from_ref);
    const Pose world_from_cam = map_.keyframe(live).world_from_cam() * live_from_ref * r.reference_from_cam;
    out.push_back({r.timestamp, world_from_cam});
  }
  return out;
}

Trajectory System::keyframe_trajectory() const {
  std::lock_guard lock(map_mutex_);
  Trajectory out;
  for (const auto& [id, kf] : map_.keyframes()) out.push_back({kf.timestamp, kf.world_from_cam()});
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.timestamp < b.timestamp; });
  return out;
}

PointCloudData System::landmark_cloud() const {
  std::lock_guard lock(map_mutex_);
  PointCloudData cloud;
  std::vector<LandmarkId> ids;
  for (const auto& [id, lm] : map_.landmarks()) ids.push_back(id);
  std::sort(ids.begin(), ids.end());
  for (LandmarkId id : ids) cloud.points.push_back(map_.landmark(id).position.cast<float>());
  return cloud;
}

SlamStats System::stats() const {
  std::lock_guard lock(map_mutex_);
  SlamStats s;
  s.frames = records_.size();
  std::vector<double> times, cpu;
  for (const auto& r : records_) {
    if (r.tracked) ++s.tracked;
    if (r.tracking_ms > 0) {
      times.push_back(r.tracking_ms);
      cpu.push_back(r.tracking_ms_cpu);
    }
  }
  s.tracking_cpu_ms_median = percentile(cpu, 0.5);
  s.tracking_cpu_ms_p95 = percentile(cpu, 0.95);
  s.lost = s.frames - s.tracked;
  s.keyframes = map_.keyframe_count();
  s.landmarks = map_.landmark_count();
  s.relocalizations = relocalizations_;
  s.loops_closed = loops_closed_;
  s.tracking_ms_median = percentile(times, 0.5);
  s.tracking_ms_p95 = percentile(times, 0.95);
  s.tracking_ms_max = times.empty() ? 0.0 : *std::max_element(times.begin(), times.end());
  s.mapping = mapper_.stats();
  return s;
}

}  // namespace orslam::slam
