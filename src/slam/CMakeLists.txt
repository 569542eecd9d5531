orslam_add_module(slam
  SOURCES frame.cpp map.cpp matcher.cpp pose_optimizer.cpp bundle_adjustment.cpp pose_graph.cpp
          tracker.cpp new_view.cpp local_mapper.cpp place_recognition.cpp loop_consistency.cpp loop_closer.cpp dynamic_hook.cpp options.cpp system.cpp
  DEPS orslam_features orslam_geometry orslam_io orslam_bow orslam_dynamic Ceres::ceres spdlog::spdlog opencv_calib3d)
target_compile_definitions(orslam_slam PRIVATE ORSLAM_DEFAULT_VOCABULARY="${PROJECT_SOURCE_DIR}/data/orb_vocabulary.bin")
orslam_add_test(slam
  SOURCES tests/test_pose_optimizer.cpp tests/test_optimization.cpp tests/test_tum_regression.cpp tests/test_bad_input.cpp
          tests/test_matcher.cpp tests/test_triangulation.cpp tests/test_loop_consistency.cpp
          tests/test_loop_closer.cpp tests/test_loop_candidates.cpp tests/test_keyframe_culling.cpp tests/test_new_view.cpp
  DEPS orslam_slam)
# Dynamic landmark rejection end to end on a simulated sequence (issue 7).
orslam_add_test(slam_dynamic
  SOURCES tests/test_dynamic_person.cpp
  DEPS orslam_slam orslam_sim orslam_eval)
