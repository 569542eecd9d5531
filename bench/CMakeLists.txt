# Google Benchmark executables (added per module).
add_executable(bench_dynamic bench_dynamic.cpp)
target_link_libraries(bench_dynamic PRIVATE orslam_dynamic benchmark::benchmark orslam_warnings orslam_optimize)
