# Dynamic landmark rejection: LC-CRF of Du et al. and the semantic rule (issue 7).
# Plain data in, labels out: no dependency on the slam module.
orslam_add_module(dynamic
  SOURCES lc_crf.cpp crf_kernels.cpp epipolar.cpp semantic_rule.cpp frame_labelling.cpp
  DEPS orslam_core Eigen3::Eigen opencv_core opencv_calib3d)
target_include_directories(orslam_dynamic PUBLIC ${OpenCV_INCLUDE_DIRS})
orslam_add_test(dynamic
  SOURCES tests/test_lc_crf.cpp tests/test_crf_kernels.cpp tests/test_epipolar.cpp
          tests/test_semantic_rule.cpp tests/test_walking_person.cpp
          tests/test_frame_labelling.cpp
  DEPS orslam_dynamic)
