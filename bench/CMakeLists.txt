# Google Benchmark executables (added per module).
add_executable(bench_handeye bench_handeye.cpp)
target_link_libraries(bench_handeye PRIVATE orslam_calib benchmark::benchmark orslam_warnings)
