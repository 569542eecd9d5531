# Google Benchmark executables, one per module; run them from the repository root
# (some read ../shared/data). Each prints medians over --benchmark_repetitions.
add_executable(bench_eval bench_eval.cpp)
target_link_libraries(bench_eval PRIVATE orslam_eval benchmark::benchmark orslam_warnings)
add_executable(bench_segment bench_segment.cpp)
target_link_libraries(bench_segment PRIVATE orslam_segmentation benchmark::benchmark orslam_warnings)
