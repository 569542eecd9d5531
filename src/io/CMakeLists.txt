orslam_add_module(io
  SOURCES trajectory.cpp association.cpp frame_list.cpp intrinsics.cpp images.cpp adler32.cpp stored_png.cpp run_length_mask.cpp
          tum_sequence.cpp rig.cpp ply.cpp yaml_util.cpp yaml_section.cpp
  DEPS orslam_geometry yaml-cpp opencv_core opencv_imgcodecs PNG::PNG ZLIB::ZLIB)
target_include_directories(orslam_io PUBLIC ${OpenCV_INCLUDE_DIRS})
orslam_add_test(io
  SOURCES tests/test_trajectory.cpp tests/test_association.cpp tests/test_tum_sequence.cpp
          tests/test_rig.cpp tests/test_images.cpp tests/test_ply.cpp tests/test_yaml_section.cpp
          tests/test_run_length_mask.cpp tests/test_adler32.cpp
  DEPS orslam_io)
