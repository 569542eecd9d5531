// The completeness curve (the paper's Fig. 6) read from a run's metrics.json and plotted.
#include <fstream>

#include <gtest/gtest.h>

#include "core/error.h"
#include "eval/completeness.h"
#include "../../io/tests/test_util.h"

namespace orslam {
namespace {

// Two keyframes of a two-camera run, as orslam run writes them.
constexpr const char* kMetrics = R"({"completeness": {"final_fused_points": 1000, "per_keyframe": [
  {"timestamp": 1000.0, "keyframe_of": "base", "cameras": {"base": 0.25, "op": 0.0}, "fused": 0.2},
  {"timestamp": 1000.5, "keyframe_of": "op", "cameras": {"base": 0.25, "op": 0.5}, "fused": 0.6}]}})";

std::filesystem::path write(const std::string& name, const std::string& text) {
  const std::filesystem::path file = test::scratch_dir("completeness") / name;
  std::ofstream(file) << text;
  return file;
}

TEST(Completeness, ReadsTheRunsCurve) {
  const CompletenessCurve curve = read_completeness(write("metrics.json", kMetrics));
  EXPECT_EQ(curve.final_fused_points, 1000u);
  ASSERT_EQ(curve.cameras, (std::vector<std::string>{"base", "op"}));
  ASSERT_EQ(curve.steps.size(), 2u);
  EXPECT_EQ(curve.steps[1].keyframe_of, "op");
  EXPECT_DOUBLE_EQ(curve.steps[1].timestamp, 1000.5);
  EXPECT_EQ(curve.steps[1].cameras, (std::vector<double>{0.25, 0.5}));
  EXPECT_DOUBLE_EQ(curve.steps[1].fused, 0.6);
}

TEST(Completeness, FilesThatAreNoRunsMetricsNameTheFile) {
  const std::pair<const char*, const char*> bad[] = {
      {"not_json.json", "{\"completeness\": "},
      {"no_completeness.json", R"({"cameras": {}})"},
      {"no_camera.json", R"({"completeness": {"final_fused_points": 10, "per_keyframe": [
         {"timestamp": 1.0, "keyframe_of": "a", "cameras": {"a": 0.1}, "fused": 0.1},
         {"timestamp": 2.0, "keyframe_of": "a", "cameras": {"b": 0.1}, "fused": 0.2}]}})"},
      {"empty.json", R"({"completeness": {"final_fused_points": 0, "per_keyframe": []}})"}};
  for (const auto& [name, text] : bad) {
    SCOPED_TRACE(name);
    const std::filesystem::path file = write(name, text);
    try {
      read_completeness(file);
      FAIL() << "read";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
    }
  }
}

TEST(Completeness, PlotWritesAnSvgWithACurvePerCloud) {
  const std::filesystem::path plot = test::scratch_dir("completeness") / "fig6.svg";
  write_completeness_plot(plot, read_completeness(write("plot_metrics.json", kMetrics)), "run");
  std::ifstream in(plot);
  const std::string svg((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  for (const char* title : {"fused", "base", "op", "1000 points"}) EXPECT_NE(svg.find(title), std::string::npos) << title;
  EXPECT_THROW(write_completeness_plot(test::scratch_dir("completeness") / "fig6.jpg",
                                       read_completeness(write("m.json", kMetrics)), "run"),
               InputError);
}

}  // namespace
}  // namespace orslam
