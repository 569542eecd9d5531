#include "io/tum_sequence.h"

#include <algorithm>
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

}  // namespace orslam
