#include "io/yaml_section.h"

#include <gtest/gtest.h>

#include "io/tests/test_util.h"
#include "io/yaml_util.h"

namespace orslam {
namespace {

YamlSection section_of(const std::string& text) { return YamlSection(YAML::Load(text), "options.yaml"); }

TEST(YamlSection, ReadsKnownKeysAndLeavesAbsentOnesAlone) {
  auto root = section_of("a: 3\nb: {c: 0.5}\n");
  int a = 0, missing = 7;
  double c = 0;
  EXPECT_TRUE(root.read("a", a));
  EXPECT_FALSE(root.read("missing", missing));
  EXPECT_TRUE(root.section("b").read("c", c));
  EXPECT_EQ(a, 3);
  EXPECT_EQ(missing, 7);
  EXPECT_EQ(c, 0.5);
  EXPECT_NO_THROW(root.reject_unknown_keys());
}

TEST(YamlSection, UnknownKeyNamesFileLineAndFullKey) {
  auto root = section_of("a: 3\nb:\n  c: 1\n  cc: 2\n");
  int a = 0, c = 0;
  root.read("a", a);
  auto b = root.section("b");
  b.read("c", c);
  EXPECT_NO_THROW(root.reject_unknown_keys());
  const auto message = test::input_error_of([&] { b.reject_unknown_keys(); });
  EXPECT_NE(message.find("options.yaml:4"), std::string::npos) << message;
  EXPECT_NE(message.find("unknown key 'b.cc' (known here: c)"), std::string::npos) << message;
}

TEST(YamlSection, KeyNeverReadIsUnknownEvenWhenItsSectionIsAbsent) {
  auto root = section_of("x: 1\n");
  auto absent = root.section("absent");
  int v = 0;
  EXPECT_FALSE(absent.read("v", v));
  EXPECT_NO_THROW(absent.reject_unknown_keys());
  EXPECT_NE(test::input_error_of([&] { root.reject_unknown_keys(); }).find("unknown key 'x'"), std::string::npos);
}

TEST(YamlSection, BadValueAndNonMappingSectionAreErrors) {
  auto root = section_of("n: ten\ns: [1, 2]\nempty:\n");
  int n = 0;
  EXPECT_NE(test::input_error_of([&] { root.read("n", n); }).find("options.yaml:1: bad value for 'n'"),
            std::string::npos);
  EXPECT_NE(test::input_error_of([&] { root.section("s"); }).find("'s' must be a mapping"), std::string::npos);
  EXPECT_NO_THROW(root.section("empty").reject_unknown_keys());  // `empty:` with nothing under it
}

// YAML reads .nan and .inf as numbers; no setting means them, and a NaN focal length or
// pose passed every "must be positive" test (NaN compares false) and tracked nothing.
TEST(YamlSection, NanAndInfinityAreNoNumbers) {
  auto root = section_of("fx: .nan\nfy: .inf\nd: [0.1, -.inf]\nok: 2.5\npose: [0, 0, .nan, 0, 0, 0, 1]\n");
  double fx = 0, fy = 0, ok = 0;
  std::vector<double> d;
  EXPECT_NE(test::input_error_of([&] { root.read("fx", fx); }).find("options.yaml:1: 'fx' must be a finite number"),
            std::string::npos);
  EXPECT_NE(test::input_error_of([&] { root.read("fy", fy); }).find("options.yaml:2:"), std::string::npos);
  EXPECT_NE(test::input_error_of([&] { root.read("d", d); }).find("options.yaml:3: 'd' must be a finite number"),
            std::string::npos);
  EXPECT_TRUE(root.read("ok", ok));
  EXPECT_EQ(ok, 2.5);
  const YAML::Node node = YAML::Load("pose: [0, 0, .nan, 0, 0, 0, 1]\n");
  EXPECT_NE(test::input_error_of([&] { yaml_pose(node["pose"], "rig.yaml", "pose"); }).find("not a finite number"),
            std::string::npos);
}

}  // namespace
}  // namespace orslam
