add_executable(bench_render ${CMAKE_CURRENT_LIST_DIR}/bench_render.cpp)
target_link_libraries(bench_render PRIVATE orslam_sim benchmark::benchmark orslam_warnings orslam_optimize)
target_compile_definitions(bench_render PRIVATE ORSLAM_BENCH_SHARED_DATA="${ORSLAM_SHARED_DATA}")
