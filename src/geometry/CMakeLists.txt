orslam_add_module(geometry
  SOURCES se3.cpp camera.cpp alignment.cpp
  DEPS orslam_core Eigen3::Eigen)
orslam_add_test(geometry
  SOURCES tests/test_se3.cpp tests/test_camera.cpp tests/test_alignment.cpp
  DEPS orslam_geometry)
