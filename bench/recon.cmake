# Reconstruction kernels (recon); Open3D / PCL baselines when the packages are installed
# (libopen3d-dev, libpcl-dev: benchmark only, never linked into the library).
add_executable(bench_recon ${CMAKE_CURRENT_LIST_DIR}/bench_recon.cpp)
target_link_libraries(bench_recon PRIVATE orslam_recon benchmark::benchmark orslam_warnings)
target_include_directories(bench_recon PRIVATE ${CMAKE_CURRENT_LIST_DIR})
find_package(Open3D QUIET)
if(Open3D_FOUND)
  target_sources(bench_recon PRIVATE ${CMAKE_CURRENT_LIST_DIR}/bench_recon_open3d.cpp)
  target_link_libraries(bench_recon PRIVATE Open3D::Open3D)
endif()
# PCL located by hand: Debian's PCLConfig.cmake drags in VTK, whose config fails
# without MPI, which would break the configure step for everyone.
find_path(PCL_BENCH_INCLUDE pcl/point_types.h PATH_SUFFIXES pcl-1.13 pcl-1.14 pcl-1.12)
find_library(PCL_BENCH_COMMON pcl_common)
find_library(PCL_BENCH_FILTERS pcl_filters)
find_library(PCL_BENCH_SEARCH pcl_search)
find_library(PCL_BENCH_KDTREE pcl_kdtree)
find_library(PCL_BENCH_FEATURES pcl_features)
find_library(PCL_BENCH_REGISTRATION pcl_registration)
find_package(OpenMP QUIET)
if(PCL_BENCH_INCLUDE AND PCL_BENCH_COMMON AND PCL_BENCH_FILTERS AND PCL_BENCH_SEARCH AND PCL_BENCH_KDTREE
   AND PCL_BENCH_FEATURES AND PCL_BENCH_REGISTRATION AND OpenMP_CXX_FOUND)
  target_sources(bench_recon PRIVATE ${CMAKE_CURRENT_LIST_DIR}/bench_recon_pcl.cpp)
  # PCL's templates instantiate Eigen code on float 3-vectors that GCC 12 flags with
  # -Warray-bounds inside Eigen's headers (Umeyama, cross products), not in this file.
  set_source_files_properties(${CMAKE_CURRENT_LIST_DIR}/bench_recon_pcl.cpp PROPERTIES COMPILE_OPTIONS -Wno-array-bounds)
  target_include_directories(bench_recon SYSTEM PRIVATE ${PCL_BENCH_INCLUDE})
  target_link_libraries(bench_recon PRIVATE ${PCL_BENCH_REGISTRATION} ${PCL_BENCH_FEATURES} ${PCL_BENCH_FILTERS}
                        ${PCL_BENCH_SEARCH} ${PCL_BENCH_KDTREE} ${PCL_BENCH_COMMON} OpenMP::OpenMP_CXX)
endif()
