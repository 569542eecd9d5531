cmake_minimum_required(VERSION 3.25)
project(orslam VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(CompilerOptions)
include(OrslamModules)

# Real recorded data shared beside the repository (never copied into it).
set(ORSLAM_SHARED_DATA "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data" CACHE PATH "shared data folder")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs features2d calib3d dnn)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Ceres REQUIRED)
find_package(TBB REQUIRED)
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)  # stored_png.cpp checks Adler-32 and CRC with it
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)

enable_testing()
include(GoogleTest)

# Every module lives in src/<module>/ with its own CMakeLists.txt (orslam_add_module)
# and its tests in src/<module>/tests/ (orslam_add_test).
file(GLOB ORSLAM_MODULE_LISTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*/CMakeLists.txt)
foreach(module_list ${ORSLAM_MODULE_LISTS})
  get_filename_component(module_dir ${module_list} DIRECTORY)
  add_subdirectory(${module_dir})
endforeach()

add_subdirectory(apps/orslam)
add_subdirectory(bench)
