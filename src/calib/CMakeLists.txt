orslam_add_module(calib
  SOURCES board.cpp handeye.cpp refine.cpp synthetic.cpp captures.cpp handeye_io.cpp rig_calibration.cpp
  DEPS orslam_io orslam_geometry opencv_core opencv_imgproc opencv_imgcodecs opencv_calib3d Ceres::ceres TBB::tbb)
target_include_directories(orslam_calib PUBLIC ${OpenCV_INCLUDE_DIRS})
orslam_add_test(calib
  SOURCES tests/test_handeye.cpp tests/test_board.cpp tests/test_rig_calibration.cpp tests/test_franka.cpp tests/test_cli.cpp tests/test_simulated_rig.cpp
          tests/synthetic_rig.cpp
  DEPS orslam_calib orslam_sim nlohmann_json::nlohmann_json)
