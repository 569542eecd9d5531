orslam_add_module(slam
  SOURCES frame.cpp map.cpp matcher.cpp pose_optimizer.cpp bundle_adjustment.cpp pose_graph.cpp
          tracker.cpp local_mapper.cpp options.cpp system.cpp
  DEPS orslam_features orslam_geometry orslam_io Ceres::ceres spdlog::spdlog opencv_calib3d)
orslam_add_test(slam
  SOURCES tests/test_pose_optimizer.cpp
  DEPS orslam_slam)
