orslam_add_module(segmentation
  SOURCES mask_refinement.cpp onnx_model_check.cpp onnx_segmenter.cpp label_segmenters.cpp segmenter_config.cpp
          segment_sequence.cpp
  DEPS orslam_eval orslam_io orslam_core opencv_core opencv_imgproc opencv_dnn)
target_compile_definitions(orslam_segmentation PRIVATE ORSLAM_SOURCE_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
orslam_add_test(segmentation
  SOURCES tests/test_mask_refinement.cpp tests/test_onnx_segmenter.cpp tests/test_label_segmenters.cpp
          tests/test_segmenter_config.cpp tests/test_segment_sequence.cpp tests/test_default_model.cpp
          tests/test_onnx_model_check.cpp
  DEPS orslam_segmentation)
target_compile_definitions(test_segmentation PRIVATE
  ORSLAM_SEGMENTATION_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/tests/data"
  ORSLAM_SOURCE_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
