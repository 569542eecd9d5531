orslam_add_module(calib
  SOURCES board.cpp handeye.cpp refine.cpp synthetic.cpp
  DEPS orslam_io orslam_geometry opencv_core opencv_imgproc opencv_calib3d Ceres::ceres)
target_include_directories(orslam_calib PUBLIC ${OpenCV_INCLUDE_DIRS})
orslam_add_test(calib
  SOURCES tests/test_handeye.cpp
  DEPS orslam_calib)
