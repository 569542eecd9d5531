#pragma once
// Which X (cam_op_from_op) and Y (cam_base_from_base) a run fuses with: a calibration
// file's (`orslam run --calibration`, a rig.yaml that `orslam calibrate --out` wrote),
// else the rig.yaml's `calibration:`, else its `ground_truth:` (synthetic data) with a
// warning, the last only for a mount the rig has a camera on. Without any, a warning:
// that mount's cameras take no part in the fusion.
#include <filesystem>

#include <nlohmann/json.hpp>

#include "io/rig.h"
#include "pipeline/run_log.h"

namespace orslam::pipeline {

// report: per pose, where it came from ("source") and, where the rig has ground truth,
// how far it lies from it (error_mm, error_deg, as orslam calibrate reports them).
// InputError naming the file when it has no calibration.
RigExtrinsics choose_calibration(const RigConfig& config, const std::filesystem::path& file, RunLog& log,
                                 nlohmann::json& report);

}  // namespace orslam::pipeline
