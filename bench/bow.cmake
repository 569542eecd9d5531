add_executable(bench_bow ${CMAKE_CURRENT_LIST_DIR}/bench_bow.cpp)
target_link_libraries(bench_bow PRIVATE orslam_bow orslam_io benchmark::benchmark orslam_warnings)
target_compile_definitions(bench_bow PRIVATE ORSLAM_SHARED_DATA="${ORSLAM_SHARED_DATA}"
                           ORSLAM_VOCABULARY_FILE="${PROJECT_SOURCE_DIR}/data/orb_vocabulary.bin")
