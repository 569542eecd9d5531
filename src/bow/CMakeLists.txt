orslam_add_module(bow
  SOURCES descriptor.cpp bow_vector.cpp vocabulary.cpp vocabulary_train.cpp vocabulary_file.cpp
          keyframe_database.cpp training_images.cpp
  DEPS orslam_core opencv_core opencv_imgproc opencv_features2d)
target_include_directories(orslam_bow PUBLIC ${OpenCV_INCLUDE_DIRS})
orslam_add_test(bow
  SOURCES tests/test_descriptor.cpp tests/test_vocabulary.cpp tests/test_keyframe_database.cpp
          tests/test_training_images.cpp tests/test_place_recognition.cpp tests/test_vocab_cli.cpp
  DEPS orslam_bow orslam_io)
target_compile_definitions(test_bow PRIVATE ORSLAM_VOCABULARY_FILE="${PROJECT_SOURCE_DIR}/data/orb_vocabulary.bin")
