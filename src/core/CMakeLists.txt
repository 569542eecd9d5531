orslam_add_module(core
  SOURCES error.cpp heap_reserve.cpp percentile.cpp progress.cpp starvation_watch.cpp stop_request.cpp text_parse.cpp thread_priority.cpp
  DEPS fmt::fmt)
# Every test binary's main (orslam_add_test links it).
add_library(orslam_test_main STATIC testing/test_main.cpp)
target_link_libraries(orslam_test_main PUBLIC GTest::gtest PRIVATE orslam_core orslam_warnings)
orslam_add_test(core
  SOURCES tests/test_text_parse.cpp tests/test_progress.cpp tests/test_percentile.cpp tests/test_thread_priority.cpp
          tests/test_heap_reserve.cpp tests/test_starvation_watch.cpp tests/test_prefetch_queue.cpp
          tests/test_stop_request.cpp
  DEPS orslam_core)
