#include <cstdio>
#include <thread>
#include <vector>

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

// The cameras' threads step one progress line; no step is lost.
TEST(Progress, ThreadsShareOne) {
  std::FILE* sink = std::tmpfile();
  {
    Progress progress("frames", 4000, false, sink);
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t) {
      threads.emplace_back([&] {
        for (int i = 0; i < 1000; ++i) progress.step();
      });
    }
    for (std::thread& t : threads) t.join();
    EXPECT_EQ(progress.status().rfind("frames: 4000/4000", 0), 0u) << progress.status();
  }
  std::fclose(sink);
}

}  // namespace
}  // namespace orslam
