add_executable(bench_segment ${CMAKE_CURRENT_LIST_DIR}/bench_segment.cpp)
target_link_libraries(bench_segment PRIVATE orslam_segmentation benchmark::benchmark orslam_warnings)
