#include "fusion/table_sides.h"

#include <cmath>
#include <cstdint>

#include <fmt/format.h>

#include "core/error.h"

namespace orslam::fusion {

void TableSideOptions::validate() const {
  if (!(beyond > 0.0) || !(spacing > 0.0) || !(corner_margin >= 0.0) || !(depth_margin > 0.0)) {
    throw ConfigError("table side_beyond, side_spacing and side_depth_margin must be positive, side_corner_margin >= 0");
  }
  if (!(known_length >= 0.0) || !(known_width >= 0.0)) {
    throw ConfigError("table known_length and known_width must be >= 0 (0: not known)");
  }
  if (!(min_seen_fraction > 0.0 && min_seen_fraction <= 1.0)) {
    throw ConfigError(fmt::format("table side_min_seen_fraction = {} must lie in (0, 1]", min_seen_fraction));
  }
}

namespace {

// Metres of the depth reading at a pixel; 0 when there is none.
double depth_at(const DepthView& view, int u, int v) {
  if (view.depth.type() == CV_32FC1) return view.depth.at<float>(v, u);
  return static_cast<double>(view.depth.at<std::uint16_t>(v, u)) / view.depth_scale;
}

// Some view's depth lies at least depth_margin beyond the point.
bool seen_past(const Eigen::Vector3d& point_base, std::span<const DepthView> views, double depth_margin) {
  for (const DepthView& view : views) {
    if (view.depth.empty()) continue;
    const Eigen::Vector3d p = view.cam_from_base * point_base;
    if (p.z() <= 0.0) continue;
    const Eigen::Vector2d pixel = view.camera.project(p);
    if (!view.camera.in_image(pixel)) continue;
    const int u = static_cast<int>(pixel.x()), v = static_cast<int>(pixel.y());
    if (u < 0 || v < 0 || u >= view.depth.cols || v >= view.depth.rows) continue;
    const double reading = depth_at(view, u, v);
    if (reading > 0.0 && reading >= p.z() + depth_margin) return true;
  }
  return false;
}

}  // namespace

std::array<bool, 4> seen_table_sides(const TableGeometry& table, std::span<const DepthView> views,
                                     const TableSideOptions& options) {
  options.validate();
  const double half_length = 0.5 * table.size.x(), half_width = 0.5 * table.size.y();
  std::array<bool, 4> seen{};
  for (int side = 0; side < 4; ++side) {
    const bool along_x = side < 2;  // the +x and -x ends run along y
    const double sign = side % 2 == 0 ? 1.0 : -1.0;
    const double half_run = (along_x ? half_width : half_length) - options.corner_margin;
    const double offset = sign * ((along_x ? half_length : half_width) + options.beyond);
    const int n = half_run > 0.0 ? 1 + static_cast<int>(std::floor(2.0 * half_run / options.spacing)) : 1;
    int seen_points = 0;
    for (int i = 0; i < n; ++i) {
      const double run = n == 1 ? 0.0 : -half_run + 2.0 * half_run * i / (n - 1);
      const Eigen::Vector3d point_table = along_x ? Eigen::Vector3d(offset, run, 0.0) : Eigen::Vector3d(run, offset, 0.0);
      if (seen_past(table.base_from_table * point_table, views, options.depth_margin)) ++seen_points;
    }
    seen[side] = seen_points >= options.min_seen_fraction * n;
  }
  return seen;
}

void extend_to_known_size(TableGeometry& table, const TableSideOptions& options) {
  if (!table.sides_seen) return;
  const std::array<double, 2> known{options.known_length, options.known_width};
  for (int axis = 0; axis < 2; ++axis) {
    const bool plus_seen = (*table.sides_seen)[2 * axis], minus_seen = (*table.sides_seen)[2 * axis + 1];
    const double missing = known[axis] - table.size[axis];
    if (known[axis] <= 0.0 || missing <= 0.0 || plus_seen == minus_seen) continue;
    // The centre moves half the missing length towards the unseen side.
    const Eigen::Vector3d shift = (plus_seen ? -0.5 : 0.5) * missing * table.base_from_table.rotation().col(axis);
    table.base_from_table.translation() += shift;
    table.box_centre_base += shift;
    table.size[axis] = known[axis];
    table.sides_extended[2 * axis + (plus_seen ? 1 : 0)] = true;
  }
}

}  // namespace orslam::fusion
