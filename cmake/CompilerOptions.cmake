# Strict warnings, set once for every orslam target (KISS-ICP style).
add_library(orslam_warnings INTERFACE)
target_compile_options(orslam_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wcast-align
  -Woverloaded-virtual -Wimplicit-fallthrough
  -Wno-maybe-uninitialized)
add_library(orslam_optimize INTERFACE)
# -fno-math-errno: no code reads errno after a math call; it lets sqrt vectorize (kNN sums).
target_compile_options(orslam_optimize INTERFACE $<$<CONFIG:Release>:-O3 -march=x86-64-v2 -fno-math-errno>)
