// The main of every test binary: GoogleTest's, with the CLI's heap setting
// (apps/orslam/main.cpp), so that tests that simulate sequences or run the pipeline in
// their own process allocate as `orslam` does (page faults were 12% of a simulation).
#include <gtest/gtest.h>

#include "core/heap_reserve.h"

int main(int argc, char** argv) {
  orslam::keep_freed_heap_memory();
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
