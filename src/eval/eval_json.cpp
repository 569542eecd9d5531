#include "eval/eval_json.h"

#include <optional>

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
  // Over no frame the statistics are null, not a DICE of 0 that a script would average in.
  const auto figure = [&](double value) { return dice.frames == 0 ? nlohmann::json() : nlohmann::json(value); };
  return {{"mean", figure(dice.mean)},
          {"std", figure(dice.std)},
          {"median", figure(dice.median)},
          {"frames", dice.frames},
          {"frames_both_empty", dice.frames_both_empty},
          {"frames_missing_prediction", dice.frames_missing_prediction}};
}

nlohmann::json dice_per_frame_json(const DiceSummary& dice) {
  nlohmann::json frames = nlohmann::json::object();
  for (const FrameDice& f : dice.per_frame) frames[f.frame] = f.dice ? nlohmann::json(*f.dice) : nlohmann::json();
  return frames;
}

DiceSummary dice_from_json(const nlohmann::json& j) {
  DiceSummary dice;
  const auto figure = [&](const char* key) { return j.at(key).is_null() ? 0.0 : j.at(key).get<double>(); };
  dice.mean = figure("mean");
  dice.std = figure("std");
  dice.median = figure("median");
  dice.frames = j.at("frames").get<std::size_t>();
  dice.frames_both_empty = j.value("frames_both_empty", std::size_t{0});
  dice.frames_missing_prediction = j.value("frames_missing_prediction", std::size_t{0});
  const nlohmann::json per_frame = j.value("per_frame", nlohmann::json::object());
  for (const auto& [frame, value] : per_frame.items()) {
    dice.per_frame.push_back({frame, value.is_number() ? std::optional(value.get<double>()) : std::nullopt});
  }
  return dice;
}

}  // namespace orslam
