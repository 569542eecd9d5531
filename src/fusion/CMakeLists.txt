orslam_add_module(fusion
  SOURCES rig_frames.cpp fusion.cpp table_geometry.cpp table_sides.cpp
  DEPS orslam_recon orslam_io orslam_geometry)
orslam_add_test(fusion
  SOURCES tests/test_rig_frames.cpp tests/test_fusion.cpp tests/test_table_geometry.cpp
          tests/test_table_sides.cpp tests/test_sim_reconstruction.cpp
  DEPS orslam_fusion orslam_sim)  # the simulator only generates test data
