# Strict warnings, set once for every orslam target (KISS-ICP style).
add_library(orslam_warnings INTERFACE)
target_compile_options(orslam_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wcast-align
  -Woverloaded-virtual -Wimplicit-fallthrough
  -Wno-maybe-uninitialized)
add_library(orslam_optimize INTERFACE)
# x86-64-v2, not v3 or native: with AVX, Eigen's fixed-size types (Matrix4d, Isometry3d) take
# 32-byte alignment, while code built without it (Debian's Ceres and Open3D, targets that do not
# link orslam_optimize) places them at 16; a v3 build crashed on its first aligned load, and
# measured only 0-4% faster in bench_recon.
# -fno-math-errno: no code reads errno after a math call; it lets sqrt vectorize (kNN sums).
target_compile_options(orslam_optimize INTERFACE $<$<CONFIG:Release>:-O3 -march=x86-64-v2 -fno-math-errno>)
