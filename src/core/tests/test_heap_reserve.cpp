#include <gtest/gtest.h>

#include <cstring>
#include <thread>
#include <vector>

#include <sys/resource.h>

#include "core/heap_reserve.h"

namespace orslam {
namespace {

long this_thread_minor_faults() {
  rusage usage{};
  getrusage(RUSAGE_THREAD, &usage);
  return usage.ru_minflt;
}

// Allocates `bytes` in blocks of mixed sizes (1 MiB down to 16 KiB) and writes all of
// them; returns the blocks (vectors), to be held or dropped.
std::vector<std::vector<char>> allocate_and_write(std::size_t bytes) {
  std::vector<std::vector<char>> blocks;
  blocks.reserve(4096);
  std::size_t size = std::size_t{1} << 20, done = 0;
  while (done < bytes) {
    blocks.emplace_back(size, 'x');
    done += size;
    size = size > (std::size_t{16} << 10) ? size / 2 : std::size_t{1} << 20;
  }
  return blocks;
}

// Within the reserve, a thread's allocations find resident pages; beyond it, fresh ones
// fault in. (32 MiB and more: larger than anything else this test binary allocates, so
// the thread's heap cannot hold that much resident memory from earlier tests.)
TEST(HeapReserve, AllocationsWithinTheReserveTouchResidentPages) {
  if (!keep_freed_heap_memory()) GTEST_SKIP() << "no glibc: the heap cannot be told to keep its memory";
  constexpr std::size_t kMiB = std::size_t{1} << 20;
  constexpr long kPagesPerMiB = 256;
  long within = -1, beyond = -1;
  std::thread([&] {
    prefault_thread_heap(64 * kMiB);
    const long start = this_thread_minor_faults();
    const auto held = allocate_and_write(32 * kMiB);
    within = this_thread_minor_faults() - start;
    const long middle = this_thread_minor_faults();
    const auto more = allocate_and_write(48 * kMiB);  // 80 MiB held: 16 MiB past the reserve
    beyond = this_thread_minor_faults() - middle;
  }).join();
  EXPECT_LT(within, 32 * kPagesPerMiB / 20);  // under 5% of the pages written
  EXPECT_GT(beyond, 8 * kPagesPerMiB);        // at least half the 16 MiB past it
}

}  // namespace
}  // namespace orslam
