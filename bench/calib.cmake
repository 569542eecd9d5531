add_executable(bench_handeye ${CMAKE_CURRENT_LIST_DIR}/bench_handeye.cpp)
target_link_libraries(bench_handeye PRIVATE orslam_calib benchmark::benchmark orslam_warnings)
