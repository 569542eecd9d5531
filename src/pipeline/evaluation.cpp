#include "pipeline/evaluation.h"

#include <chrono>
#include <map>

#include <opencv2/imgproc.hpp>
#include <spdlog/spdlog.h>

#include "core/error.h"
#include "io/images.h"
#include "recon/depth_points.h"
#include "recon/point_grid.h"
#include "recon/reprojection.h"
#include "recon/voxel_grid.h"
#include "segmentation/mask_refinement.h"
#include "segmentation/segmenter_config.h"

namespace orslam::pipeline {

namespace {

double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

// world_from_cam of the tracked frame with exactly this timestamp.
const Pose* pose_at(const Trajectory& trajectory, double t) {
  const auto it = trajectory.begin() + static_cast<std::ptrdiff_t>(first_pose_from(trajectory, t - 1e-6));
  if (it == trajectory.end() || std::abs(it->timestamp - t) > 1e-4) return nullptr;
  return &it->pose;
}

}  // namespace

std::vector<FrameMasks> reproject_camera(const RigCameraStream& stream, const CameraResult& camera,
                                         const recon::Points* fused_world, const PipelineOptions& options,
                                         const RigPose& rig_pose, const std::function<void()>& step) {
  const CameraIntrinsics& intrinsics = stream.camera.intrinsics;
  const int width = intrinsics.camera.width, height = intrinsics.camera.height;
  recon::ReprojectionOptions ro = options.reprojection;
  ro.label = static_cast<std::uint8_t>(kOrTable);
  std::vector<FrameMasks> out;
  for (std::size_t i = 0; i < stream.frames.size(); i += static_cast<std::size_t>(options.evaluation.dice_stride)) {
    const RgbdFrame& frame = stream.frames[i];
    FrameMasks m;
    m.frame_index = i;
    m.timestamp = frame.timestamp;
    const cv::Mat empty = cv::Mat::zeros(height, width, CV_8UC1);
    cv::Mat slam = empty, fused = empty;
    const Pose* world_from_cam = pose_at(camera.trajectory, frame.timestamp);
    std::optional<Pose> rig_world_from_cam;
    if (!world_from_cam && fused_world && rig_pose) rig_world_from_cam = rig_pose(frame.timestamp);
    const auto start = std::chrono::steady_clock::now();
    cv::Mat depth;
    if (world_from_cam || rig_world_from_cam) {
      try {
        depth = read_depth_image(frame.depth, width, height);
      } catch (const Error&) {
        depth.release();  // no occlusion test without depth
      }
    }
    const auto render = [&](const recon::Points& points, const Pose& world_from_this_cam) {
      return recon::reproject_mask(points, intrinsics.camera, world_from_this_cam.inverse(), ro, depth, intrinsics.depth_scale);
    };
    if (world_from_cam) {
      m.tracked = true;
      if (!camera.table.empty()) slam = render(camera.table, *world_from_cam);
      if (!fused_world) {
        fused = slam;
      } else if (!fused_world->empty()) {
        fused = render(*fused_world, *world_from_cam);
      }
    } else {
      // SLAM lost this frame: the pipeline handed on its refined network mask, and the
      // fused cloud where the rest of the rig places the camera.
      if (const auto it = camera.network_labels.find(i); it != camera.network_labels.end()) {
        cv::Mat table = empty.clone();
        table.setTo(kOrTable, refine_mask(it->second.unpack(), options.segmenter.refinement) == kOrTable);
        slam = table;
        fused = table;
      }
      if (rig_world_from_cam) {
        fused = render(*fused_world, *rig_world_from_cam);
        m.fused_by_rig = true;
      }
    }
    m.slam = RunLengthMask::pack(slam);
    m.fused = fused.data == slam.data ? m.slam : RunLengthMask::pack(fused);
    if (world_from_cam) m.reproject_ms = ms_since(start);
    out.push_back(std::move(m));
    if (step) step();
  }
  return out;
}

CameraDice evaluate_camera_masks(const RigCameraStream& stream, const CameraResult& camera,
                                 const std::vector<FrameMasks>& masks, Segmenter& segmenter,
                                 const std::filesystem::path& camera_out_dir, const std::function<void()>& step) {
  const CameraIntrinsics& intrinsics = stream.camera.intrinsics;
  const int width = intrinsics.camera.width, height = intrinsics.camera.height;
  const cv::Size size(width, height);
  for (const char* kind : {"network", "slam", "fused"}) std::filesystem::create_directories(camera_out_dir / "masks" / kind);
  CameraDice result;
  std::vector<FrameDice> network, slam, fused;
  bool any_labels = false;
  std::size_t unsegmented = 0;  // evaluated frames the segmenter could not segment
  for (const FrameMasks& m : masks) {
    if (step) step();
    const RgbdFrame& frame = stream.frames[m.frame_index];
    cv::Mat labels;
    if (const auto it = camera.network_labels.find(m.frame_index); it != camera.network_labels.end()) {
      labels = it->second.unpack();
    } else {
      const auto start = std::chrono::steady_clock::now();
      try {
        labels = segmenter.segment(load_segmenter_input(frame, segmenter.needs(), size));
        result.network_eval_ms.push_back(ms_since(start));
      } catch (const InputError& e) {
        spdlog::warn("{}: frame {} ({:.6f}): not segmented for the evaluation ({})", stream.camera.name, m.frame_index,
                     frame.timestamp, e.what());
      }
    }
    const std::string name = timestamp_file_name(frame.timestamp);
    if (!labels.empty()) write_png(camera_out_dir / "masks" / "network" / name, labels);
    const cv::Mat slam_mask = m.slam.unpack(), fused_mask = m.fused.unpack();
    write_png(camera_out_dir / "masks" / "slam" / name, slam_mask);
    write_png(camera_out_dir / "masks" / "fused" / name, fused_mask);
    if (frame.labels.empty()) continue;
    cv::Mat truth;
    try {
      truth = read_label_image(frame.labels, width, height);
    } catch (const InputError& e) {
      // An unreadable ground-truth file costs its frame's DICE, not the run's outputs.
      spdlog::warn("{}: frame {} ({:.6f}): left out of the DICE ({})", stream.camera.name, m.frame_index, frame.timestamp,
                   e.what());
      continue;
    }
    any_labels = true;
    if (labels.empty()) {
      ++unsegmented;
    } else {
      network.push_back({name, dice_coefficient(labels, truth, kOrTable)});
    }
    slam.push_back({name, dice_coefficient(slam_mask, truth, kOrTable)});
    fused.push_back({name, dice_coefficient(fused_mask, truth, kOrTable)});
  }
  if (any_labels) {
    result.network = summarize_dice(network);
    result.network->frames_missing_prediction = unsegmented;
    result.slam = summarize_dice(slam);
    result.fused = summarize_dice(fused);
  }
  return result;
}

std::size_t true_surface_frames(const RigSequence& sequence, const EvaluationOptions& options) {
  const auto stride = static_cast<std::size_t>(options.truth_frame_stride);
  std::size_t n = 0;
  for (const RigCameraStream& stream : sequence.streams) {
    if (!stream.ground_truth.empty()) n += (stream.frames.size() + stride - 1) / stride;
  }
  return n;
}

std::optional<recon::Points> true_table_surface(const RigSequence& sequence, const EvaluationOptions& options,
                                                const std::function<void()>& step) {
  recon::VoxelAccumulator truth(recon::VoxelGridOptions{.voxel_size = options.truth_voxel_size});
  const cv::Mat kernel = cv::getStructuringElement(
      cv::MORPH_ELLIPSE, cv::Size(2 * options.truth_erode_px + 1, 2 * options.truth_erode_px + 1));
  bool any = false;
  for (const RigCameraStream& stream : sequence.streams) {
    if (stream.ground_truth.empty()) continue;
    const CameraIntrinsics& intrinsics = stream.camera.intrinsics;
    const int width = intrinsics.camera.width, height = intrinsics.camera.height;
    const recon::DepthBackProjector projector(intrinsics.camera, intrinsics.depth_scale);
    for (std::size_t i = 0; i < stream.frames.size(); i += static_cast<std::size_t>(options.truth_frame_stride)) {
      if (step) step();
      const RgbdFrame& frame = stream.frames[i];
      if (frame.labels.empty() || frame.depth.empty()) continue;
      Pose world_from_cam;
      if (!interpolate_pose(stream.ground_truth, frame.timestamp, world_from_cam, 0.0)) continue;
      cv::Mat table, depth;
      try {
        table = read_label_image(frame.labels, width, height) == kOrTable;
        depth = read_depth_image(frame.depth, width, height);
      } catch (const InputError& e) {
        spdlog::warn("{}: frame {} ({:.6f}): left out of the true table surface ({})", stream.camera.name, i,
                     frame.timestamp, e.what());
        continue;
      }
      if (options.truth_erode_px > 0) cv::erode(table, table, kernel);
      const recon::Points points = projector.back_project(depth, table);
      truth.add(recon::transform_points(world_from_cam, points));
      any = true;
    }
  }
  if (!any || truth.size() == 0) return std::nullopt;
  return truth.centroids();
}

std::optional<Pose> room_from_base_at(const RigSequence& sequence, double t) {
  if (sequence.base_ground_truth.empty() || !sequence.config.ground_truth ||
      !sequence.config.ground_truth->marker_from_base) {
    return std::nullopt;
  }
  Pose world_from_marker;
  if (!interpolate_pose(sequence.base_ground_truth, t, world_from_marker, 0.05)) return std::nullopt;
  return world_from_marker * *sequence.config.ground_truth->marker_from_base;
}

double fraction_within(const recon::Points& points, const recon::Points& truth, double tolerance) {
  if (points.empty() || truth.empty()) return 0.0;
  // Cells as wide as the tolerance: a query reads its own cell and the few neighbours
  // within reach.
  const auto radius = static_cast<float>(tolerance);
  const recon::PointGrid grid(truth, radius);
  std::size_t within = 0;
  for (const Eigen::Vector3f& p : points) {
    std::uint32_t index = 0;
    float d2 = 0.0f;
    if (grid.nearest(p, radius, index, d2)) ++within;
  }
  return static_cast<double>(within) / static_cast<double>(points.size());
}

}  // namespace orslam::pipeline
