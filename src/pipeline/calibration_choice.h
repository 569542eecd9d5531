#pragma once
// Which poses place a run's cameras on the robot: X (cam_op_from_op), Y
// (cam_base_from_base) and, for rigs with more than one camera on a mount, each
// camera's own cam_from_mount (io/rig.h). Each pose comes from a calibration file
// (`orslam run --calibration`, a rig.yaml that `orslam calibrate --out` wrote), else the
// rig.yaml's `calibration:`, else its `ground_truth:` (synthetic data) with a warning,
// the last only where a camera needs it. A camera left without a place is warned of:
// it takes no part in the fusion.
#include <filesystem>

#include <nlohmann/json.hpp>

#include "io/rig.h"
#include "pipeline/run_log.h"

namespace orslam::pipeline {

// report: per pose (X_cam_op_from_op, Y_cam_base_from_base, cameras.<name>), where it
// came from ("source") and, where the rig has ground truth, how far it lies from it
// (error_mm, error_deg, as orslam calibrate reports them).
// InputError naming the file when it has no calibration or names a camera the rig lacks.
RigExtrinsics choose_calibration(const RigConfig& config, const std::filesystem::path& file, RunLog& log,
                                 nlohmann::json& report);

}  // namespace orslam::pipeline
