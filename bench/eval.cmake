add_executable(bench_eval ${CMAKE_CURRENT_LIST_DIR}/bench_eval.cpp)
target_link_libraries(bench_eval PRIVATE orslam_eval benchmark::benchmark orslam_warnings)
