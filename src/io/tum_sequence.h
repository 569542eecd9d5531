#pragma once
// TUM RGB-D sequences (rgb.txt, depth.txt, optional groundtruth.txt), read as is.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "io/frame_list.h"
#include "io/intrinsics.h"
#include "io/trajectory.h"

namespace orslam {

// One associated frame. ir/labels are empty paths where the sequence has none.
struct RgbdFrame {
  double timestamp = 0.0;  // the colour image's timestamp
  std::filesystem::path rgb;
  double depth_timestamp = 0.0;
  std::filesystem::path depth;
  std::filesystem::path ir;
  std::filesystem::path labels;
};

struct TumSequence {
  std::filesystem::path dir;
  CameraIntrinsics intrinsics;
  std::vector<RgbdFrame> frames;  // sorted by timestamp
  Trajectory ground_truth;        // world_from_cam; empty when the file is absent
};

// Associates rgb and depth by nearest timestamp within max_difference (associate.py).
std::vector<RgbdFrame> associate_rgb_depth(const std::vector<StampedFile>& rgb, const std::vector<StampedFile>& depth,
                                           double max_difference = 0.02);

// Throws InputError when the folder or a list is missing or malformed.
TumSequence open_tum_sequence(const std::filesystem::path& dir, const CameraIntrinsics& intrinsics,
                              double max_difference = 0.02);

// Reads the first frames (colour, depth, and IR and labels where listed) until one reads
// whole, and throws InputError naming the file when none of the first few does (not
// found, another size than `camera`, a wrong pixel type): a recording whose every frame
// is so fails in one line before the work, not with a warning for each frame, while one
// broken frame stays a warning. size_source says where the size came from, for the message.
void check_first_frames(const std::vector<RgbdFrame>& frames, const PinholeCamera& camera, const std::string& size_source);

// A warning when the first readable depth image of `frames`, in metres by depth_scale,
// has its median reading outside 0.3-8 m (an RGB-D sensor's range): a depth_scale that
// does not fit the files (1000 for millimetres, 5000 for TUM's fifths of a millimetre)
// scales every map and trajectory by its error, without any other sign. nullopt otherwise.
std::optional<std::string> implausible_depth_scale(const std::vector<RgbdFrame>& frames, double depth_scale);

}  // namespace orslam
