#pragma once
// `orslam run --calibrate DIR`: the run calibrates its cameras to the robot first, from
// DIR's checkerboard captures (calib/rig_calibration.h: X by hand-eye, Y and further
// cameras' poses through the board), instead of taking a calibration file made by an
// earlier `orslam calibrate`. The result goes to OUT/calibration.yaml, which this run
// takes (calibration_choice.h) and later runs can take with --calibration.
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "io/rig.h"
#include "pipeline/run_log.h"

namespace orslam::pipeline {

struct CalibrationCaptures {
  // rig.yaml, calibration/captures.txt and calibration/<camera>/<id>.png: the rig folder
  // itself when its recording holds them, or captures taken before.
  std::filesystem::path dir;
  std::string board;    // inner corners COLSxROWS (empty: rig.yaml's ground_truth, else 9x6)
  double square = 0.0;  // metres (0: rig.yaml's ground_truth, else 0.025)
};

// Writes out_dir/calibration.yaml (a copy of the captures' rig.yaml with `calibration:`)
// and returns its path. The log gets each capture left out and what X and Y came from;
// report: the captures' folder and counts, the hand-eye's mean residuals.
// InputError when the captures' rig.yaml lists other cameras than rig_cameras (the run's);
// otherwise throws as calib::calibrate_rig does (unusable captures name their folder).
std::filesystem::path calibrate_from_captures(const CalibrationCaptures& captures, const std::vector<RigCamera>& rig_cameras,
                                              const std::filesystem::path& out_dir, RunLog& log, nlohmann::json& report);

}  // namespace orslam::pipeline
