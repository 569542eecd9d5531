#include <gtest/gtest.h>

#include <thread>

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include "core/thread_priority.h"

namespace orslam {
namespace {

int this_thread_nice() { return getpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid))); }

// Only the calling thread is lowered; threads it creates afterwards start at its value;
// asking for less than the current value changes nothing.
TEST(ThreadPriority, LowersOnlyTheCallingThread) {
  const int process_nice = this_thread_nice();
  if (process_nice >= 18) GTEST_SKIP() << "the test process already runs at nice " << process_nice;
  int lowered = -100, kept = -100, child = -100;
  std::thread([&] {
    EXPECT_TRUE(lower_this_thread_priority(process_nice + 2));
    lowered = this_thread_nice();
    EXPECT_TRUE(lower_this_thread_priority(process_nice + 1));
    kept = this_thread_nice();
    std::thread([&] { child = this_thread_nice(); }).join();
  }).join();
  EXPECT_EQ(lowered, process_nice + 2);
  EXPECT_EQ(kept, process_nice + 2);
  EXPECT_EQ(child, process_nice + 2);
  EXPECT_EQ(this_thread_nice(), process_nice);
  EXPECT_TRUE(lower_this_thread_priority(0));
  EXPECT_EQ(this_thread_nice(), process_nice);
}

}  // namespace
}  // namespace orslam
