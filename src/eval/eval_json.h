#pragma once
// The JSON objects that `orslam eval` prints and `orslam run` stores in metrics.json.
#include <nlohmann/json.hpp>

#include "eval/ate.h"
#include "eval/dice.h"
#include "eval/rpe.h"

namespace orslam {

// {"rmse", "mean", "median", "std", "min", "max", "pairs"} in metres (plus "scale" with Sim(3)).
nlohmann::json ate_to_json(const AteResult& ate, bool with_scale);
// {"trans_rmse", "trans_mean", "rot_rmse_deg", "rot_mean_deg", "pairs", "delta", "unit"}.
nlohmann::json rpe_to_json(const RpeResult& rpe, const RpeOptions& options);
// {"mean", "std", "median", "frames", "frames_both_empty", "frames_missing_prediction"};
// mean, std and median null over no frame.
nlohmann::json dice_to_json(const DiceSummary& dice);
// {"<frame>": DICE or null (the class in neither mask)}, the frames named by their files.
nlohmann::json dice_per_frame_json(const DiceSummary& dice);
// dice_to_json's object, with "per_frame" where it has one, read back (orslam report).
// nlohmann::json's exceptions for a malformed object.
DiceSummary dice_from_json(const nlohmann::json& j);

}  // namespace orslam
