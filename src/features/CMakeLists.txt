orslam_add_module(features
  SOURCES orb_extractor.cpp quadtree.cpp descriptor_matching.cpp
  DEPS orslam_core opencv_core opencv_imgproc opencv_features2d)
target_include_directories(orslam_features PUBLIC ${OpenCV_INCLUDE_DIRS})
orslam_add_test(features
  SOURCES tests/test_orb_extractor.cpp tests/test_descriptor_matching.cpp
  DEPS orslam_features)
