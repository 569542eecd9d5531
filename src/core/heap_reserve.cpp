#include "core/heap_reserve.h"

#include <cstdlib>
#include <vector>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace orslam {

bool keep_freed_heap_memory() {
#if defined(__GLIBC__)
  // 32 MiB: glibc's largest mmap threshold (DEFAULT_MMAP_THRESHOLD_MAX on 64 bits).
  // Setting either value also stops glibc adjusting them as blocks get freed.
  const bool mmap_set = mallopt(M_MMAP_THRESHOLD, 32 << 20) == 1;
  const bool trim_set = mallopt(M_TRIM_THRESHOLD, 1 << 30) == 1;
  return mmap_set && trim_set;
#else
  return false;
#endif
}

void prefault_thread_heap(std::size_t bytes) {
  constexpr std::size_t kBlock = std::size_t{1} << 20;
  constexpr std::size_t kPage = 4096;
  std::vector<char*> blocks;
  blocks.reserve(bytes / kBlock + 1);
  for (std::size_t done = 0; done < bytes; done += kBlock) {
    auto* block = static_cast<char*>(std::malloc(kBlock));
    if (block == nullptr) break;  // no memory to spare: nothing to pre-fault
    // volatile: the writes must happen although the block is freed unread.
    volatile char* touch = block;
    for (std::size_t at = 0; at < kBlock; at += kPage) touch[at] = 0;
    blocks.push_back(block);
  }
  for (char* block : blocks) std::free(block);
}

}  // namespace orslam
