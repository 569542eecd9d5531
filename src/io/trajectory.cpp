#include "io/trajectory.h"

#include <algorithm>
#include <fstream>

#include <fmt/format.h>

#include "core/error.h"
#include "core/text_parse.h"

namespace orslam {

Trajectory read_trajectory(const std::filesystem::path& path) {
  Trajectory trajectory;
  // Typical TUM lines are 50-100 characters; reserving avoids regrowth (page faults
  // dominate on million-pose files).
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(path, ec);
  if (!ec) trajectory.reserve(static_cast<std::size_t>(bytes / 48));
  for_each_data_line(path, [&](std::size_t line, const std::vector<std::string_view>& fields) {
    if (fields.size() != 8) {
      throw InputError(path, line,
                       fmt::format("expected 8 columns (timestamp tx ty tz qx qy qz qw), found {}", fields.size()));
    }
    double v[8];
    for (std::size_t i = 0; i < 8; ++i) v[i] = field_as_double(path, line, fields, i);
    if (!trajectory.empty() && v[0] <= trajectory.back().timestamp) {
      throw InputError(path, line,
                       fmt::format("timestamp {} is {} the previous one ({}); timestamps must increase strictly",
                                   fields[0], v[0] == trajectory.back().timestamp ? "equal to" : "before",
                                   trajectory.back().timestamp));
    }
    const double qnorm = std::sqrt(v[4] * v[4] + v[5] * v[5] + v[6] * v[6] + v[7] * v[7]);
    if (qnorm < 1e-9) throw InputError(path, line, "quaternion has zero norm");
    trajectory.push_back({v[0], pose_from_tq(v[1], v[2], v[3], v[4], v[5], v[6], v[7])});
  });
  return trajectory;
}

void write_trajectory(const std::filesystem::path& path, const Trajectory& trajectory,
                      const std::string& header_comment) {
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path);
  if (!out) throw InputError(path, "cannot be written");
  if (!header_comment.empty()) out << "# " << header_comment << '\n';
  out << "# timestamp tx ty tz qx qy qz qw\n";
  std::string buffer;
  for (const StampedPose& sp : trajectory) {
    const auto tq = pose_to_tq(sp.pose);
    // {} formats doubles with the shortest representation that round-trips.
    buffer.clear();
    fmt::format_to(std::back_inserter(buffer), "{} {} {} {} {} {} {} {}\n", sp.timestamp, tq[0], tq[1], tq[2],
                   tq[3], tq[4], tq[5], tq[6]);
    out << buffer;
  }
  if (!out) throw InputError(path, "write failed");
}

std::size_t first_pose_from(const Trajectory& trajectory, double t) {
  const auto after = std::lower_bound(trajectory.begin(), trajectory.end(), t,
                                      [](const StampedPose& sp, double value) { return sp.timestamp < value; });
  return static_cast<std::size_t>(after - trajectory.begin());
}

bool interpolate_pose(const Trajectory& trajectory, double t, Pose& pose, double max_extrapolation) {
  if (trajectory.empty()) return false;
  if (t <= trajectory.front().timestamp) {
    if (trajectory.front().timestamp - t > max_extrapolation) return false;
    pose = trajectory.front().pose;
    return true;
  }
  if (t >= trajectory.back().timestamp) {
    if (t - trajectory.back().timestamp > max_extrapolation) return false;
    pose = trajectory.back().pose;
    return true;
  }
  const auto after = trajectory.begin() + static_cast<std::ptrdiff_t>(first_pose_from(trajectory, t));
  const auto before = after - 1;
  const double s = (t - before->timestamp) / (after->timestamp - before->timestamp);
  pose = interpolate(before->pose, after->pose, s);
  return true;
}

}  // namespace orslam
