#include "eval/eval_json.h"

namespace orslam {

nlohmann::json ate_to_json(const AteResult& ate, bool with_scale) {
  nlohmann::json j = {{"rmse", ate.error.rmse}, {"mean", ate.error.mean}, {"median", ate.error.median},
                      {"std", ate.error.std},   {"min", ate.error.min},   {"max", ate.error.max},
                      {"pairs", ate.error.count}};
  if (with_scale) j["scale"] = ate.gt_from_est.scale;
  return j;
}

nlohmann::json rpe_to_json(const RpeResult& rpe, const RpeOptions& options) {
  return {{"trans_rmse", rpe.trans_rmse}, {"trans_mean", rpe.trans_mean}, {"rot_rmse_deg", rpe.rot_rmse_deg},
          {"rot_mean_deg", rpe.rot_mean_deg}, {"pairs", rpe.pairs}, {"delta", options.delta},
          {"unit", to_string(options.unit)}};
}

nlohmann::json dice_to_json(const DiceSummary& dice) {
  return {{"mean", dice.mean},
          {"std", dice.std},
          {"median", dice.median},
          {"frames", dice.frames},
          {"frames_both_empty", dice.frames_both_empty},
          {"frames_missing_prediction", dice.frames_missing_prediction}};
}

}  // namespace orslam
