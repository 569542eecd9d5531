#include "pipeline/run_warnings.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/error.h"
#include "fusion/rig_frames.h"
#include "io/tum_sequence.h"

namespace orslam::pipeline {

void warn_of_depth_scales(const RigSequence& sequence, RunLog& log) {
  for (const RigCameraStream& s : sequence.streams) {
    if (const auto warning = implausible_depth_scale(s.frames, s.camera.intrinsics.depth_scale)) {
      log.warn(fmt::format("camera '{}': {}", s.camera.name, *warning));
    }
  }
}

// The OP cameras have no place in the base frame within a hole.
void warn_of_kinematics_gaps(const RigSequence& sequence, RunLog& log) {
  const bool op_cameras = std::any_of(sequence.streams.begin(), sequence.streams.end(),
                                      [](const RigCameraStream& s) { return s.camera.mount == Mount::op; });
  if (!op_cameras) return;
  const auto gaps = fusion::kinematics_gaps(sequence.kinematics);
  constexpr std::size_t kListed = 3;
  for (std::size_t g = 0; g < std::min(gaps.size(), kListed); ++g) {
    log.warn(fmt::format("kinematics.txt skips {:.3f} s, from t = {:.3f} to {:.3f}: the OP cameras take no part in the "
                         "fusions between",
                         gaps[g].second - gaps[g].first, gaps[g].first, gaps[g].second));
  }
  if (gaps.size() > kListed) log.warn(fmt::format("kinematics.txt has {} more such gaps", gaps.size() - kListed));
}

// The final fusion's ICP between the cameras' clouds: with a good calibration it moves a
// cloud a few millimetres (1-9 mm and at most 0.4 degrees over 24 runs, eight minutes long too);
// a move beyond these bounds, or one the fusion refused, says X, Y or the kinematics are off.
void warn_of_calibration_errors(const fusion::FusionResult& fusion, RunLog& log) {
  constexpr double kLargeTranslation = 0.03, kLargeRotationDeg = 2.0;
  for (const fusion::CameraAlignment& a : fusion.cameras) {
    if (a.icp.iterations == 0) continue;  // the reference cloud, or too few points
    const Pose& move = a.icp.target_from_source;
    const double mm = move.translation().norm() * 1000.0, deg = rotation_angle(move.rotation()) * 180.0 / M_PI;
    if (a.icp_applied && mm <= kLargeTranslation * 1000.0 && deg <= kLargeRotationDeg) continue;
    const std::string what =
        a.icp_applied
            ? fmt::format("lay {:.0f} mm and {:.1f} deg off the other cameras' in the base frame, which the ICP corrected",
                          mm, deg)
            : fmt::format("found no fit to the other cameras' in the base frame (the ICP's {:.0f} mm and {:.1f} deg, "
                          "with {} points near them, lie beyond fusion.icp_*), and is fused as calibrated",
                          mm, deg, a.icp.num_inliers);
    log.warn(fmt::format("fusion: {}'s cloud {} (a few mm with a good calibration): check the calibration (X, Y) and the "
                         "kinematics",
                         a.name, what));
  }
}

std::string unplaced_reason(const RigSequence& sequence, const RigExtrinsics& calibration, std::size_t c, double t) {
  const RigCamera& camera = sequence.streams[c].camera;
  std::string why;
  if (!camera_on_mount(calibration, sequence.config.cameras, camera, &why)) return why;
  if (camera.mount == Mount::op) {
    if (sequence.kinematics.empty()) return "the rig has no kinematics.txt";
    try {
      fusion::op_from_base_at(sequence.kinematics, t);
    } catch (const DegenerateInputError& e) {
      // Often a clock apart from the cameras' (kinematics stamped on another machine).
      return fmt::format("kinematics.txt: {}", e.what());
    }
  }
  return "no tracked pose near that time";
}

}  // namespace orslam::pipeline
