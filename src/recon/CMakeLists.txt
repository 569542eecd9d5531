orslam_add_module(recon
  SOURCES point_cloud.cpp voxel_hash.cpp voxel_grid.cpp point_grid.cpp knn_grid.cpp outlier_removal.cpp normals.cpp
          icp.cpp depth_points.cpp label_evidence.cpp semantic_map.cpp reprojection.cpp objects.cpp
  DEPS orslam_geometry orslam_core opencv_core opencv_imgproc TBB::tbb)
target_include_directories(orslam_recon PUBLIC ${OpenCV_INCLUDE_DIRS})
orslam_add_test(recon
  SOURCES tests/test_voxel_grid.cpp tests/test_point_grid.cpp tests/test_outlier_removal.cpp tests/test_icp.cpp
          tests/test_semantic_map.cpp tests/test_reprojection.cpp tests/test_label_evidence.cpp tests/test_objects.cpp
  DEPS orslam_recon)
