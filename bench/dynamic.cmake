add_executable(bench_dynamic ${CMAKE_CURRENT_LIST_DIR}/bench_dynamic.cpp)
target_link_libraries(bench_dynamic PRIVATE orslam_dynamic benchmark::benchmark orslam_warnings orslam_optimize)
