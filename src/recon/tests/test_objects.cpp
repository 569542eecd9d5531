#include <gtest/gtest.h>

#include <algorithm>

#include "core/error.h"
#include "recon/objects.h"

namespace orslam::recon {
namespace {

// A grid of points 1 cm apart: nx x ny of them from `corner` along the axes u and v.
Points grid(const Eigen::Vector3f& corner, const Eigen::Vector3f& u, const Eigen::Vector3f& v, int nx, int ny) {
  Points points;
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) points.push_back(corner + 0.01f * (static_cast<float>(i) * u + static_cast<float>(j) * v));
  }
  return points;
}

Points joined(std::initializer_list<Points> parts) {
  Points all;
  for (const Points& part : parts) all.insert(all.end(), part.begin(), part.end());
  return all;
}

std::size_t kept_in(const Points& points, const std::vector<std::uint8_t>& keep, float min_x, float max_x) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < points.size(); ++i) n += keep[i] && points[i].x() >= min_x && points[i].x() <= max_x;
  return n;
}

const Eigen::Vector3f kX = Eigen::Vector3f::UnitX(), kY = Eigen::Vector3f::UnitY(), kZ = Eigen::Vector3f::UnitZ();

// A 1.5 x 0.6 m table top (9000 points), its pedestal 25 cm below (2000, 22%) and a
// patch of wall 2 m beyond the table's end (1080, 12%, the share of the one seen in a
// 600-frame run): the pedestal is near, the wall far.
TEST(Objects, AFarPatchNeedsMoreOfTheTableThanANearOne) {
  const Points top = grid({0.0f, 0.0f, 0.0f}, kX, kY, 150, 60);
  const Points pedestal = grid({0.5f, 0.1f, -0.25f}, kX, kY, 50, 40);
  const Points wall = grid({3.5f, 0.0f, -0.5f}, kY, kZ, 36, 30);
  const Points cloud = joined({top, pedestal, wall});
  const ObjectRule rule;  // 5 cm, a tenth; 0.5 m, a quarter
  std::vector<std::uint8_t> keep = kept_objects(cloud, rule);
  EXPECT_EQ(kept_in(cloud, keep, -1.0f, 2.0f), top.size() + pedestal.size());
  EXPECT_EQ(kept_in(cloud, keep, 3.0f, 4.0f), 0u);

  ObjectRule near_rule_only = rule;
  near_rule_only.far_min_fraction = rule.min_fraction;
  keep = kept_objects(cloud, near_rule_only);
  EXPECT_EQ(kept_in(cloud, keep, 3.0f, 4.0f), wall.size());

  const Points large_wall = grid({3.5f, 0.0f, -0.5f}, kY, kZ, 60, 45);  // 2700 points, 30%
  const Points with_large_wall = joined({top, pedestal, large_wall});
  keep = kept_objects(with_large_wall, rule);
  EXPECT_EQ(kept_in(with_large_wall, keep, 3.0f, 4.0f), large_wall.size());
}

// A person over the table hides a 40 cm stretch of it from the camera: the part beyond
// (a fifth of the rest) stays, linked through the far gap; a floor patch 2 m off does
// not, nor a small patch 15 cm beside the table (a person's arm, 3%).
TEST(Objects, APartOfTheTableBeyondAShadowStays) {
  const Points near_part = grid({0.0f, 0.0f, 0.0f}, kX, kY, 100, 60);
  const Points far_part = grid({1.4f, 0.0f, 0.0f}, kX, kY, 20, 60);  // 1200 points, 20%
  const Points floor_patch = grid({0.0f, 2.0f, -0.9f}, kX, kY, 30, 30);  // 900, 15%
  const Points arm = grid({0.2f, 0.75f, 0.0f}, kX, kY, 18, 10);
  const Points cloud = joined({near_part, far_part, floor_patch, arm});
  const std::vector<std::uint8_t> keep = kept_objects(cloud, ObjectRule{});
  EXPECT_EQ(std::count(keep.begin(), keep.end(), 1), static_cast<std::ptrdiff_t>(near_part.size() + far_part.size()));
  EXPECT_EQ(largest_object(cloud, 0.05).size(), near_part.size());
  EXPECT_TRUE(kept_objects({}, ObjectRule{}).empty());
}

TEST(Objects, RuleValidationNamesItsOwnerAndKey) {
  ObjectRule rule;
  rule.far_gap = 0.0;
  try {
    rule.validate("fusion");
    FAIL() << "a zero far gap passed";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "fusion far_object_gap = 0 must be positive");
  }
  rule = {};
  rule.gap = -0.1;
  try {
    rule.validate("fusion", "single_camera_");
    FAIL() << "a negative gap passed";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "fusion single_camera_object_gap = -0.1 must be positive");
  }
  rule = {};
  rule.far_min_fraction = 1.5;
  EXPECT_THROW(rule.validate("semantic_map"), ConfigError);
}

}  // namespace
}  // namespace orslam::recon
