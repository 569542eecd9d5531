# Per-frame tracking time of `orslam slam` in sequential mode on the shared TUM frames (640 x 480).
add_executable(bench_tracking ${CMAKE_CURRENT_LIST_DIR}/bench_tracking.cpp)
target_link_libraries(bench_tracking PRIVATE orslam_slam benchmark::benchmark orslam_warnings)
target_compile_definitions(bench_tracking PRIVATE ORSLAM_SHARED_DATA="${ORSLAM_SHARED_DATA}")
