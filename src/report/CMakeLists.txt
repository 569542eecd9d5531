orslam_add_module(report
  SOURCES html.cpp metrics_values.cpp paper_results.cpp report_figures.cpp run_report.cpp
  DEPS orslam_eval orslam_io nlohmann_json::nlohmann_json opencv_core opencv_imgcodecs opencv_imgproc)
orslam_add_test(report
  SOURCES tests/test_run_report.cpp
  DEPS orslam_report orslam_pipeline orslam_sim)
