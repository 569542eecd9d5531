orslam_add_module(sim
  SOURCES random.cpp texture.cpp mesh.cpp renderer.cpp sensor.cpp robot.cpp people.cpp scene.cpp motion.cpp
          sim_options.cpp simulate.cpp
  DEPS orslam_io orslam_geometry orslam_core opencv_core opencv_imgproc opencv_imgcodecs spdlog::spdlog fmt::fmt TBB::tbb)
# The fallback for a relative texture_dir (scene.cpp): the source tree, beside which ../shared/data sits.
target_compile_definitions(orslam_sim PRIVATE ORSLAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
orslam_add_test(sim
  SOURCES tests/test_renderer.cpp tests/test_simulate.cpp tests/test_calibration.cpp
  DEPS orslam_sim opencv_features2d opencv_calib3d)
