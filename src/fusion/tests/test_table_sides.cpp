#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <vector>

#include "core/error.h"
#include "fusion/table_sides.h"

namespace orslam::fusion {
namespace {

// A table top 2.0 x 0.6 m at 0.9 m over the floor (base frame, axes along its sides),
// drapes hanging 0.4 m down each side, and boxes (people) standing on the floor.
struct Box {
  Eigen::Vector3d low, high;
};
constexpr double kLength = 2.0, kWidth = 0.6, kHeight = 0.9;

// Distance along the ray p + t d to the box's surface (slab method), or infinity.
double hit_box(const Eigen::Vector3d& p, const Eigen::Vector3d& d, const Box& box) {
  double t_near = 0.0, t_far = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-12) {
      if (p[a] < box.low[a] || p[a] > box.high[a]) return std::numeric_limits<double>::infinity();
      continue;
    }
    double t0 = (box.low[a] - p[a]) / d[a], t1 = (box.high[a] - p[a]) / d[a];
    if (t0 > t1) std::swap(t0, t1);
    t_near = std::max(t_near, t0);
    t_far = std::min(t_far, t1);
  }
  return t_near <= t_far && t_near > 0.0 ? t_near : std::numeric_limits<double>::infinity();
}

// The camera at `eye` looking at `target` (z forward, y down, world z up).
Pose camera_looking_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d base_from_cam_rotation;
  base_from_cam_rotation << x, y, z;
  return make_pose(base_from_cam_rotation, eye).inverse();
}

// Depth image of the scene: floor, the table (top and drapes as one solid box) and people.
DepthView render(const Eigen::Vector3d& eye, const std::vector<Box>& people, bool float_depth) {
  DepthView view;
  view.camera = {.width = 160, .height = 120, .fx = 110.0, .fy = 110.0, .cx = 80.0, .cy = 60.0, .distortion = {}};
  view.cam_from_base = camera_looking_at(eye, Eigen::Vector3d(0.0, 0.0, kHeight));
  const Pose base_from_cam = view.cam_from_base.inverse();
  std::vector<Box> solids = people;
  solids.push_back({{-kLength / 2, -kWidth / 2, kHeight - 0.4}, {kLength / 2, kWidth / 2, kHeight}});
  cv::Mat depth(view.camera.height, view.camera.width, float_depth ? CV_32FC1 : CV_16UC1, cv::Scalar(0));
  for (int v = 0; v < depth.rows; ++v) {
    for (int u = 0; u < depth.cols; ++u) {
      const Eigen::Vector3d ray_cam((u + 0.5 - view.camera.cx) / view.camera.fx, (v + 0.5 - view.camera.cy) / view.camera.fy, 1.0);
      const Eigen::Vector3d d = base_from_cam.rotation() * ray_cam;  // t along it = depth along z
      double t = d.z() < 0.0 ? -eye.z() / d.z() : std::numeric_limits<double>::infinity();  // the floor
      for (const Box& b : solids) t = std::min(t, hit_box(eye, d, b));
      if (!std::isfinite(t) || t > 8.0) continue;
      if (float_depth) {
        depth.at<float>(v, u) = static_cast<float>(t);
      } else {
        depth.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(std::lround(t * 1000.0));
      }
    }
  }
  view.depth = depth;
  return view;
}

// The box fitted to a cloud of the table: its top at kHeight, its +x end `short_x`
// short of the true one.
TableGeometry fitted_table(double short_x = 0.0) {
  TableGeometry table;
  table.size = Eigen::Vector3d(kLength - short_x, kWidth, 0.4);
  table.base_from_table = make_pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(-short_x / 2, 0.0, kHeight));
  table.box_centre_base = table.base_from_table * Eigen::Vector3d(0.0, 0.0, -0.2);
  return table;
}

const Eigen::Vector3d kEyeBesideTheTable(-1.2, -2.0, 2.0);  // off the -x, -y corner, looking down at the centre

TEST(TableSides, AViewFromAboveSeesPastEverySideOfAWholeTable) {
  for (const bool float_depth : {false, true}) {
    const DepthView view = render(kEyeBesideTheTable, {}, float_depth);
    const std::array<bool, 4> seen = seen_table_sides(fitted_table(), std::span(&view, 1));
    EXPECT_EQ(seen, (std::array<bool, 4>{true, true, true, true})) << "float depth " << float_depth;
  }
}

// Past the end of a box 0.3 m short lies more table: the depth there is the point's
// own, so that end has not been seen to end; nor has any with no view.
TEST(TableSides, AnEndTheCloudStopsShortOfIsNotSeen) {
  const DepthView view = render(kEyeBesideTheTable, {}, false);
  EXPECT_EQ(seen_table_sides(fitted_table(0.3), std::span(&view, 1)), (std::array<bool, 4>{false, true, true, true}));
  EXPECT_EQ(seen_table_sides(fitted_table(), std::span<const DepthView>{}), (std::array<bool, 4>{}));
}

// People standing along the near (-y) side hide where it ends in this view (and some of
// the far side behind them); a second view, from the far side, sees past it.
TEST(TableSides, ASideHiddenByPeopleIsSeenFromAnotherView) {
  const std::vector<Box> people{{{-0.9, -0.8, 0.0}, {0.9, -0.5, 1.8}}};
  std::vector<DepthView> views{render(kEyeBesideTheTable, people, false)};
  const std::array<bool, 4> seen_from_one = seen_table_sides(fitted_table(), views);
  EXPECT_FALSE(seen_from_one[3]);
  EXPECT_TRUE(seen_from_one[1]);  // the -x end, beside the people
  views.push_back(render(Eigen::Vector3d(0.5, 2.2, 2.2), people, false));
  EXPECT_EQ(seen_table_sides(fitted_table(), views), (std::array<bool, 4>{true, true, true, true}));
}

// With the table's size known, the end not seen moves out to it; a seen one holds.
TEST(TableSides, AnUnseenEndGrowsToTheKnownSize) {
  const DepthView view = render(kEyeBesideTheTable, {}, false);
  TableGeometry table = fitted_table(0.3);
  table.sides_seen = seen_table_sides(table, std::span(&view, 1));
  TableSideOptions options;
  extend_to_known_size(table, options);  // size not known: nothing moves
  EXPECT_NEAR(table.size.x(), kLength - 0.3, 1e-12);
  options.known_length = kLength;
  options.known_width = kWidth + 0.1;  // both sides across seen: held
  extend_to_known_size(table, options);
  EXPECT_NEAR(table.size.x(), kLength, 1e-12);
  EXPECT_NEAR(table.size.y(), kWidth, 1e-12);
  EXPECT_LT(table.base_from_table.translation().head<2>().norm(), 1e-12);  // the true centre
  EXPECT_NEAR(table.box_centre_base.x(), 0.0, 1e-12);
  EXPECT_EQ(table.sides_extended, (std::array<bool, 4>{true, false, false, false}));
  // A box as long as the table, or one no side of which was looked at, stays as it is.
  TableGeometry whole = fitted_table();
  whole.sides_seen = std::array<bool, 4>{false, true, true, true};
  options.known_length = kLength - 0.01;
  extend_to_known_size(whole, options);
  EXPECT_NEAR(whole.size.x(), kLength, 1e-12);
  TableGeometry unlooked = fitted_table(0.3);
  extend_to_known_size(unlooked, options);
  EXPECT_EQ(unlooked.sides_extended, (std::array<bool, 4>{}));
}

TEST(TableSides, BadOptionsAreConfigErrors) {
  TableSideOptions options;
  options.min_seen_fraction = 0.0;
  EXPECT_THROW(options.validate(), ConfigError);
  options = {};
  options.beyond = -0.1;
  EXPECT_THROW(options.validate(), ConfigError);
  options = {};
  options.known_width = -0.6;
  EXPECT_THROW(options.validate(), ConfigError);
}

}  // namespace
}  // namespace orslam::fusion
