add_executable(bench_io ${CMAKE_CURRENT_LIST_DIR}/bench_io.cpp)
target_link_libraries(bench_io PRIVATE orslam_io ZLIB::ZLIB benchmark::benchmark orslam_warnings)
