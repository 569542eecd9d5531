#include "io/tum_sequence.h"

#include <algorithm>
#include <cstdint>
#include <optional>

#include <fmt/format.h>

#include "core/error.h"
#include "io/association.h"
#include "io/images.h"

namespace orslam {

std::vector<RgbdFrame> associate_rgb_depth(const std::vector<StampedFile>& rgb, const std::vector<StampedFile>& depth,
                                           double max_difference) {
  const std::vector<double> rgb_t = timestamps_of(rgb);
  const std::vector<double> depth_t = timestamps_of(depth);
  std::vector<RgbdFrame> frames;
  for (const IndexPair& m : associate_timestamps(rgb_t, depth_t, max_difference)) {
    RgbdFrame f;
    f.timestamp = rgb[m.a].timestamp;
    f.rgb = rgb[m.a].path;
    f.depth_timestamp = depth[m.b].timestamp;
    f.depth = depth[m.b].path;
    frames.push_back(std::move(f));
  }
  return frames;
}

TumSequence open_tum_sequence(const std::filesystem::path& dir, const CameraIntrinsics& intrinsics,
                              double max_difference) {
  if (!std::filesystem::is_directory(dir)) throw InputError(dir, "sequence folder not found");
  TumSequence seq;
  seq.dir = dir;
  seq.intrinsics = intrinsics;
  seq.frames = associate_rgb_depth(read_frame_list(dir / "rgb.txt"), read_frame_list(dir / "depth.txt"),
                                   max_difference);
  if (seq.frames.empty()) throw InputError(dir / "rgb.txt", "no colour frame has a depth frame within 0.02 s");
  if (std::filesystem::exists(dir / "groundtruth.txt")) seq.ground_truth = read_trajectory(dir / "groundtruth.txt");
  return seq;
}

void check_first_frames(const std::vector<RgbdFrame>& frames, const PinholeCamera& camera, const std::string& size_source) {
  constexpr std::size_t kFramesTried = 5;
  std::optional<InputError> first_error;
  for (std::size_t i = 0; i < std::min(kFramesTried, frames.size()); ++i) {
    const RgbdFrame& frame = frames[i];
    try {
      read_gray_image(frame.rgb, camera.width, camera.height);
      read_depth_image(frame.depth, camera.width, camera.height);
      if (!frame.ir.empty()) read_ir_image(frame.ir);  // any size: the network scales its mask
      if (!frame.labels.empty()) read_label_image(frame.labels, camera.width, camera.height);
      return;
    } catch (const InputError& e) {
      if (!first_error) first_error.emplace(e.file(), e.line(), fmt::format("{} ({})", e.problem(), size_source));
    }
  }
  if (first_error) throw *first_error;
}

std::optional<std::string> implausible_depth_scale(const std::vector<RgbdFrame>& frames, double depth_scale) {
  constexpr std::size_t kFramesTried = 5;
  constexpr double kNearest = 0.3, kFarthest = 8.0;  // metres
  for (std::size_t i = 0; i < std::min(kFramesTried, frames.size()); ++i) {
    cv::Mat depth;
    try {
      depth = read_depth_image(frames[i].depth);
    } catch (const InputError&) {
      continue;  // check_first_frames reports unreadable files
    }
    std::vector<std::uint16_t> readings;
    for (int r = 0; r < depth.rows; r += 4) {
      const auto* row = depth.ptr<std::uint16_t>(r);
      for (int c = 0; c < depth.cols; c += 4) {
        if (row[c] > 0) readings.push_back(row[c]);
      }
    }
    if (readings.empty()) continue;
    std::nth_element(readings.begin(), readings.begin() + static_cast<std::ptrdiff_t>(readings.size() / 2), readings.end());
    const double median = readings[readings.size() / 2] / depth_scale;
    if (median >= kNearest && median <= kFarthest) return std::nullopt;
    return fmt::format("{}: the median depth reads {:.2f} m with depth_scale {:g} (1000 for millimetres, 5000 for TUM's "
                       "fifths of a millimetre): is depth_scale right?",
                       frames[i].depth.string(), median, depth_scale);
  }
  return std::nullopt;
}

}  // namespace orslam
