#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "core/starvation_watch.h"

namespace orslam {
namespace {

TEST(Starvation, HoldsOnlyWhenOthersKeepTheMachineBusy) {
  const StarvationRule rule;  // under a quarter core while the machine is 90% busy
  const CpuTimes start{.process_s = 10.0, .machine_busy_s = 100.0, .machine_total_s = 200.0};
  // 3 s on 2 cores: 6 core-seconds.
  EXPECT_TRUE(starved(start, {.process_s = 10.1, .machine_busy_s = 105.9, .machine_total_s = 206.0}, 3.0, rule));
  EXPECT_NEAR(process_cores(start, {.process_s = 10.1}, 3.0), 0.1 / 3.0, 1e-12);
  // This run's own threads keep the machine busy.
  EXPECT_FALSE(starved(start, {.process_s = 15.5, .machine_busy_s = 105.9, .machine_total_s = 206.0}, 3.0, rule));
  // Little work anywhere: waiting on the disk, not on other programs.
  EXPECT_FALSE(starved(start, {.process_s = 10.1, .machine_busy_s = 100.5, .machine_total_s = 206.0}, 3.0, rule));
  // No machine figures (no /proc/stat): never.
  EXPECT_FALSE(starved({.process_s = 10.0}, {.process_s = 10.0}, 3.0, rule));
}

TEST(Starvation, ReadsThisProcessAndTheMachine) {
  const CpuTimes before = read_cpu_times();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);  // a busy test machine
  CpuTimes after = before;
  std::atomic<double> sink = 0.0;
  while (after.process_s - before.process_s < 0.05 && std::chrono::steady_clock::now() < deadline) {
    for (int i = 0; i < 100000; ++i) sink = sink + 1.0;
    after = read_cpu_times();
  }
  EXPECT_GE(after.process_s - before.process_s, 0.05);
  EXPECT_GT(after.machine_total_s, 0.0);
  EXPECT_GE(after.machine_busy_s - before.machine_busy_s, 0.0);
}

// A clock of its own: the machine fully busy, this process getting 2% of a core.
class StarvedMachine {
 public:
  explicit StarvedMachine(double process_cores) : cores_(process_cores) {}
  CpuTimes operator()() const {
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    return {.process_s = cores_ * t, .machine_busy_s = 2.0 * t, .machine_total_s = 2.0 * t};
  }

 private:
  double cores_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

TEST(StarvationWatch, WarnsOnceAfterAWindowOfStarvation) {
  const StarvationRule rule{.window_s = 0.1};
  std::atomic<int> warnings = 0;
  std::atomic<double> reported = -1.0;
  {
    StarvationWatch watch([&](double cores) { ++warnings, reported = cores; }, rule, StarvedMachine(0.02),
                          std::chrono::milliseconds(10));
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (warnings == 0 && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));  // no second warning
  }
  EXPECT_EQ(warnings, 1);
  EXPECT_NEAR(reported, 0.02, 0.005);
  {
    StarvationWatch fair([&](double) { ++warnings; }, rule, StarvedMachine(1.0), std::chrono::milliseconds(10));
    std::this_thread::sleep_for(std::chrono::milliseconds(400));
  }
  EXPECT_EQ(warnings, 1);
}

TEST(StarvationWatch, StopsAtOnceWhenItsWorkEnds) {
  const auto start = std::chrono::steady_clock::now();
  { StarvationWatch watch([](double) {}); }  // the default half-second period
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::milliseconds(200));
}

}  // namespace
}  // namespace orslam
