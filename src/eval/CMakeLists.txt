orslam_add_module(eval
  SOURCES statistics.cpp trajectory_alignment.cpp ate.cpp rpe.cpp dice.cpp dice_overlay.cpp eval_json.cpp gnuplot.cpp ate_plot.cpp completeness.cpp
  DEPS orslam_io nlohmann_json::nlohmann_json opencv_core opencv_imgcodecs opencv_imgproc)
orslam_add_test(eval
  SOURCES tests/test_statistics.cpp tests/test_ate.cpp tests/test_rpe.cpp tests/test_dice.cpp tests/test_dice_overlay.cpp tests/test_completeness.cpp tests/test_eval_cli.cpp
  DEPS orslam_eval)
