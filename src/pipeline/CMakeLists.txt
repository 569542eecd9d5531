orslam_add_module(pipeline
  SOURCES pipeline_options.cpp calibration_choice.cpp calibration_from_captures.cpp camera_stage.cpp fusion_stage.cpp evaluation.cpp run_log.cpp live_fusion.cpp run_outputs.cpp run_warnings.cpp pipeline.cpp run_summary.cpp
  DEPS orslam_calib orslam_slam orslam_segmentation orslam_recon orslam_fusion orslam_eval orslam_io orslam_core TBB::tbb)
orslam_add_test(pipeline
  SOURCES tests/test_pipeline.cpp tests/test_evaluation.cpp tests/test_calibration_choice.cpp tests/test_calibration_from_captures.cpp tests/test_fusion_stage.cpp
          tests/test_config_cli.cpp tests/test_live_fusion.cpp tests/test_demo_cli.cpp tests/test_run_outputs.cpp
  DEPS orslam_pipeline orslam_sim)
