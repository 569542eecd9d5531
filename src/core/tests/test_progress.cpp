#include <cstdio>

#include <gtest/gtest.h>

#include "core/progress.h"

namespace orslam {
namespace {

TEST(Progress, ReportsDoneOverTotal) {
  std::FILE* sink = std::tmpfile();
  Progress progress("frames", 10, false, sink);
  progress.step(4);
  EXPECT_EQ(progress.status().rfind("frames: 4/10", 0), 0u) << progress.status();
  progress.finish();
  std::rewind(sink);
  char buffer[256] = {};
  ASSERT_NE(std::fgets(buffer, sizeof buffer, sink), nullptr);
  EXPECT_NE(std::string(buffer).find("frames:"), std::string::npos);
  std::fclose(sink);
}

}  // namespace
}  // namespace orslam
