# Google Benchmark executables (added per module).
add_executable(bench_segment bench_segment.cpp)
target_link_libraries(bench_segment PRIVATE orslam_segmentation benchmark::benchmark orslam_warnings)
