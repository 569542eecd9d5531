#pragma once
// What a run warns of, or says in its warnings, about its inputs and what it made of
// them: each check is cheap, and each catches an input that would otherwise spoil the
// results without a word.
#include <cstddef>
#include <string>

#include "fusion/fusion.h"
#include "io/rig.h"
#include "pipeline/run_log.h"

namespace orslam::pipeline {

// A camera whose first depth images read a median outside an RGB-D sensor's range at
// its depth_scale (io/tum_sequence.h implausible_depth_scale).
void warn_of_depth_scales(const RigSequence& sequence, RunLog& log);

// Holes in kinematics.txt (fusion::kinematics_gaps), when the rig has OP cameras.
void warn_of_kinematics_gaps(const RigSequence& sequence, RunLog& log);

// A final fusion whose ICP moved a camera's cloud by centimetres, or refused to.
void warn_of_calibration_errors(const fusion::FusionResult& fusion, RunLog& log);

// Why the fusion could not put camera c in the robot-base frame at time t.
std::string unplaced_reason(const RigSequence& sequence, const RigExtrinsics& calibration, std::size_t c, double t);

}  // namespace orslam::pipeline
