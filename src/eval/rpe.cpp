#include "eval/rpe.h"

#include <cmath>

#include <fmt/format.h>

#include "core/error.h"
#include "core/percentile.h"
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
  // A partner must lie within half a typical step of i + delta: with delta / 2, the last
  // half second's poses all paired with the last pose, and poses before a gap in the
  // tracking with one after it, over shorter or longer intervals than delta, which the
  // per-interval figures (deg/s) do not correct for.
  std::vector<double> steps;
  for (std::size_t i = 1; i < axis.size(); ++i) {
    if (axis[i] > axis[i - 1]) steps.push_back(axis[i] - axis[i - 1]);
  }
  const double tolerance = 0.5 * percentile(steps, 0.5);  // 0 without a step: no pose is delta > 0 apart
  RpeResult result;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const double target = axis[i] + options.delta;
    const std::size_t j = closest_index(axis, target);
    if (std::abs(axis[j] - target) > tolerance) continue;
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
