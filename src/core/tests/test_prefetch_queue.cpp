#include "core/prefetch_queue.h"

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>

#include <gtest/gtest.h>

namespace orslam {
namespace {

TEST(PrefetchQueue, HandsOnEveryItemInOrder) {
  PrefetchQueue<std::string> queue(50, [](std::size_t i) { return std::to_string(i * i); });
  for (std::size_t i = 0; i < 50; ++i) EXPECT_EQ(queue.next(), std::to_string(i * i));
}

TEST(PrefetchQueue, MakesAtMostDepthItemsAhead) {
  std::atomic<std::size_t> made{0};
  PrefetchQueue<std::size_t> queue(100, [&](std::size_t i) { return ++made, i; }, 3);
  for (std::size_t taken = 0; taken < 10; ++taken) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    // Up to depth waiting, plus one made and waiting for room.
    EXPECT_LE(made.load(), taken + 3 + 1);
    EXPECT_EQ(queue.next(), taken);
  }
}

TEST(PrefetchQueue, PassesAFailureOnAtTheItemThatFailed) {
  PrefetchQueue<int> queue(10, [](std::size_t i) {
    if (i == 2) throw std::runtime_error("frame 2 is broken");
    return static_cast<int>(i);
  });
  EXPECT_EQ(queue.next(), 0);
  EXPECT_EQ(queue.next(), 1);
  try {
    queue.next();
    FAIL() << "expected the failure of item 2";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "frame 2 is broken");
  }
}

TEST(PrefetchQueue, StopsWhenDestroyedBeforeTheLastItem) {
  std::atomic<std::size_t> made{0};
  {
    PrefetchQueue<std::size_t> queue(1000000, [&](std::size_t i) { return ++made, i; }, 2);
    EXPECT_EQ(queue.next(), 0u);
  }  // must not wait for the million items
  EXPECT_LT(made.load(), 10u);
}

}  // namespace
}  // namespace orslam
