#include "eval/rpe.h"

#include <cmath>

#include <fmt/format.h>

#include "core/error.h"
#include "eval/statistics.h"
#include "io/association.h"

namespace orslam {

void RpeOptions::validate() const {
  if (!(delta > 0.0)) throw ConfigError(fmt::format("delta must be positive, got {}", delta));
  if (unit == RpeUnit::frames && delta != std::floor(delta)) {
    throw ConfigError(fmt::format("delta in frames must be a whole number, got {}", delta));
  }
  if (!(max_difference > 0.0)) throw ConfigError(fmt::format("max-diff must be positive, got {}", max_difference));
}

RpeUnit parse_rpe_unit(const std::string& text) {
  if (text == "s") return RpeUnit::seconds;
  if (text == "f") return RpeUnit::frames;
  if (text == "m") return RpeUnit::metres;
  throw ConfigError(fmt::format("unknown RPE unit '{}' (use s, f or m)", text));
}

std::string to_string(RpeUnit unit) {
  switch (unit) {
    case RpeUnit::seconds: return "s";
    case RpeUnit::frames: return "f";
    case RpeUnit::metres: return "m";
  }
  return "?";
}

RpeResult compute_rpe(const Trajectory& gt, const Trajectory& est, const RpeOptions& options) {
  options.validate();
  const std::vector<PosePair> pairs = associate_trajectories(gt, est, options.max_difference, options.offset);
  if (pairs.size() < 2) {
    throw DegenerateInputError(fmt::format("only {} poses associate within {} s; RPE needs at least 2", pairs.size(),
                                           options.max_difference));
  }
  // The coordinate along which delta is measured: estimate timestamps (as
  // evaluate_rpe.py), frame index, or travelled ground-truth distance.
  std::vector<double> axis(pairs.size());
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    switch (options.unit) {
      case RpeUnit::seconds: axis[i] = pairs[i].est_timestamp; break;
      case RpeUnit::frames: axis[i] = static_cast<double>(i); break;
      case RpeUnit::metres:
        axis[i] = i == 0 ? 0.0 : axis[i - 1] + (pairs[i].gt.translation() - pairs[i - 1].gt.translation()).norm();
        break;
    }
  }
  RpeResult result;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const double target = axis[i] + options.delta;
    const std::size_t j = closest_index(axis, target);
    if (std::abs(axis[j] - target) > options.delta / 2.0) continue;
    const Pose gt_delta = pairs[i].gt.inverse() * pairs[j].gt;
    const Pose est_delta = pairs[i].est.inverse() * pairs[j].est;
    const Pose error = gt_delta.inverse() * est_delta;
    result.trans_errors.push_back(error.translation().norm());
    result.rot_errors_deg.push_back(rotation_angle(error.linear()) * 180.0 / M_PI);
    result.index_pairs.emplace_back(i, j);
  }
  if (result.trans_errors.empty()) {
    throw DegenerateInputError(fmt::format("no pose pair is {} {} apart (trajectory spans {:.3f} {})", options.delta,
                                           to_string(options.unit), axis.back() - axis.front(),
                                           to_string(options.unit)));
  }
  const ErrorStatistics trans = compute_statistics(result.trans_errors);
  const ErrorStatistics rot = compute_statistics(result.rot_errors_deg);
  result.trans_rmse = trans.rmse;
  result.trans_mean = trans.mean;
  result.rot_rmse_deg = rot.rmse;
  result.rot_mean_deg = rot.mean;
  result.pairs = result.trans_errors.size();
  return result;
}

}  // namespace orslam
