# Google Benchmark executables. Each module lists its own in bench/<module>.cmake
# (so parallel work never edits one shared list); run them from the repository root
# (some read ../shared/data). Each prints medians over --benchmark_repetitions.
file(GLOB ORSLAM_BENCH_LISTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(bench_list ${ORSLAM_BENCH_LISTS})
  include(${bench_list})
endforeach()
