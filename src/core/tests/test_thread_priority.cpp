#include <gtest/gtest.h>

#include <thread>

#include <sched.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include "core/error.h"
#include "core/thread_priority.h"

namespace orslam {
namespace {

int this_thread_nice() { return getpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid))); }
bool this_thread_idle() { return sched_getscheduler(0) == SCHED_IDLE; }
ThreadPriority nice(int value) { return {.nice = value}; }

// Only the calling thread is lowered; threads it creates afterwards start at its value;
// asking for less than the current value changes nothing.
TEST(ThreadPriority, LowersOnlyTheCallingThread) {
  const int process_nice = this_thread_nice();
  if (process_nice >= 18) GTEST_SKIP() << "the test process already runs at nice " << process_nice;
  int lowered = -100, kept = -100, child = -100;
  std::thread([&] {
    EXPECT_TRUE(lower_this_thread_priority(nice(process_nice + 2)));
    lowered = this_thread_nice();
    EXPECT_TRUE(lower_this_thread_priority(nice(process_nice + 1)));
    kept = this_thread_nice();
    std::thread([&] { child = this_thread_nice(); }).join();
  }).join();
  EXPECT_EQ(lowered, process_nice + 2);
  EXPECT_EQ(kept, process_nice + 2);
  EXPECT_EQ(child, process_nice + 2);
  EXPECT_EQ(this_thread_nice(), process_nice);
  EXPECT_TRUE(lower_this_thread_priority(nice(0)));
  EXPECT_EQ(this_thread_nice(), process_nice);
}

// SCHED_IDLE lies below every nice value: a nice value asked for afterwards keeps it.
TEST(ThreadPriority, IdleIsBelowEveryNiceValue) {
  if (this_thread_idle()) GTEST_SKIP() << "the test process already runs SCHED_IDLE";
  bool accepted = false, idle = false, still_idle = false, child_idle = false;
  std::thread([&] {
    accepted = lower_this_thread_priority({.idle = true});
    if (!accepted) return;
    idle = this_thread_idle();
    EXPECT_TRUE(lower_this_thread_priority(nice(19)));
    still_idle = this_thread_idle();
    std::thread([&] { child_idle = this_thread_idle(); }).join();
  }).join();
  if (!accepted) GTEST_SKIP() << "this system refuses SCHED_IDLE (sched_setscheduler)";
  EXPECT_TRUE(idle);
  EXPECT_TRUE(still_idle);
  EXPECT_TRUE(child_idle);
  EXPECT_FALSE(this_thread_idle());
}

TEST(ThreadPriority, ParsesIdleOrANiceValue) {
  EXPECT_EQ(ThreadPriority::parse("idle", "k"), ThreadPriority{.idle = true});
  EXPECT_EQ(ThreadPriority::parse("19", "k"), nice(19));
  EXPECT_EQ(ThreadPriority::parse("0", "k"), nice(0));
  EXPECT_THROW(ThreadPriority::parse("20", "k"), ConfigError);
  EXPECT_THROW(ThreadPriority::parse("-1", "k"), ConfigError);
  EXPECT_THROW(ThreadPriority::parse("low", "k"), ConfigError);
  EXPECT_THROW(ThreadPriority::parse("5x", "k"), ConfigError);
  EXPECT_EQ(ThreadPriority::parse(nice(7).to_string(), "k"), nice(7));
  EXPECT_EQ(lower_of(nice(3), nice(12)), nice(12));
  EXPECT_EQ(lower_of(nice(19), {.idle = true}), ThreadPriority{.idle = true});
}

}  // namespace
}  // namespace orslam
