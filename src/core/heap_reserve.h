#pragma once
// Resident heap memory for threads that must not stall on page faults. The first touch
// of a fresh page costs ~8 us on the VMs we measure on (64 MiB of fresh anonymous pages,
// touched one by one; rewriting a resident page: ~0.2 us). A keyframe worker's heap grows
// by ~2 MB per keyframe (the snapshots it keeps, maps that grow, buffers outgrown):
// ~350 faults, ~3 ms of each semantic-map update. Faulting that memory in ahead, while
// the worker waits for the next keyframe, moves the cost out of the update, as real-time
// code pre-faults its memory before its loop. The same pages get touched, only earlier.
#include <cstddef>

namespace orslam {

// Process-wide (glibc; elsewhere a no-op returning false): freed memory stays with the
// process instead of going back to the system (no heap trimming), and blocks below
// 32 MiB come from the heaps instead of fresh mappings, so memory that was touched once
// stays resident for the next allocations. Call before the threads start.
bool keep_freed_heap_memory();

// Allocates `bytes` (in 1 MiB blocks), touches every page and frees it again: the calling
// thread's next allocations up to about that much find resident pages (with
// keep_freed_heap_memory). Costs a page fault per page that was not resident, ~0.2 us
// per page that was.
void prefault_thread_heap(std::size_t bytes);

}  // namespace orslam
