# orslam_add_module(NAME SOURCES a.cpp ... DEPS orslam_x Eigen3::Eigen ...)
# Builds the static library orslam_<NAME> with include root src/ so that code
# includes "<module>/<file>.h". DEPS are public: a module's headers may use them.
function(orslam_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(orslam_${name} STATIC ${ARG_SOURCES})
  target_include_directories(orslam_${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(orslam_${name} PUBLIC ${ARG_DEPS} PRIVATE orslam_warnings orslam_optimize)
  set_property(GLOBAL APPEND PROPERTY ORSLAM_MODULES orslam_${name})
endfunction()

# orslam_add_test(NAME SOURCES t.cpp ... DEPS orslam_x ...)
# One GoogleTest executable per module; tests find the shared data through
# ORSLAM_SHARED_DATA and write scratch files under ORSLAM_TEST_TMP.
function(orslam_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(test_${name} ${ARG_SOURCES})
  target_link_libraries(test_${name} PRIVATE ${ARG_DEPS} orslam_test_main orslam_warnings)
  target_compile_definitions(test_${name} PRIVATE
    ORSLAM_SHARED_DATA="${ORSLAM_SHARED_DATA}"
    ORSLAM_TEST_TMP="${PROJECT_BINARY_DIR}/test_tmp"
    ORSLAM_BINARY="${PROJECT_BINARY_DIR}/orslam")
  gtest_discover_tests(test_${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()
