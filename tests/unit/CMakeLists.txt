motioncue_test(test_washout
  SOURCES washout/test_frames.cpp washout/test_cost.cpp washout/test_transfer_functions.cpp
          washout/test_adaptation.cpp washout/test_gradient.cpp washout/test_washback.cpp
          washout/test_param_limiter.cpp washout/test_schema.cpp washout/test_integration.cpp
          washout/test_tilt_accel.cpp washout/test_golden.cpp washout/test_reference.cpp
          washout/test_schema_gen.cpp washout/test_limited.cpp washout/test_boxcar.cpp
          ${CMAKE_SOURCE_DIR}/tests/support/reference_washout.cpp
  LIBS motioncue_washout motioncue_config motioncue_offline)
target_compile_definitions(test_washout PRIVATE MOTIONCUE_SCHEMA_GEN="$<TARGET_FILE:motioncue-schema-gen>")
motioncue_test(test_config SOURCES config/test_param_set_yaml.cpp config/test_read_file.cpp
               LIBS motioncue_config motioncue_files)
motioncue_test(test_offline SOURCES offline/test_track_csv.cpp offline/test_flight_scenarios.cpp offline/test_omct.cpp
               offline/test_freeze.cpp offline/test_flight_player.cpp offline/test_csv_columns.cpp
               offline/test_cue_metrics.cpp LIBS motioncue_offline motioncue_config)
motioncue_test(test_platform
  SOURCES platform/test_kinematics.cpp platform/test_limiter.cpp platform/test_motion_base.cpp
          platform/test_base_safety.cpp platform/test_golden.cpp
          platform/test_geometry_yaml.cpp platform/test_moog.cpp platform/test_moog_driver.cpp platform/test_frame_template.cpp platform/test_template_driver.cpp platform/test_head_cues.cpp
  LIBS motioncue_platform motioncue_config)
motioncue_test(test_supervisor SOURCES supervisor/test_supervisor.cpp LIBS motioncue_supervisor motioncue_config)
motioncue_test(test_service SOURCES service/test_convert.cpp service/test_console_text.cpp service/test_child_process.cpp
               service/test_stream_watch.cpp service/test_handoff.cpp
               service/test_match_watch.cpp service/test_cpu_list.cpp service/test_shm_reclaim.cpp
               LIBS motioncue_service motioncue_console_text)
motioncue_test(test_follow SOURCES follow/test_single_writer.cpp LIBS motioncue_follow)
motioncue_test(test_credentials SOURCES dds/test_credentials.cpp LIBS motioncue_dds)
motioncue_test(test_stages SOURCES stages/test_step_guard.cpp stages/test_washout_stage.cpp
               stages/test_actuator_stage.cpp stages/test_platform_servo.cpp stages/test_stream_order.cpp LIBS motioncue_stages motioncue_config)
motioncue_test(test_cli SOURCES cli/test_args.cpp LIBS motioncue_cli)
motioncue_test(test_station SOURCES station/test_api.cpp LIBS motioncue_station)
motioncue_test(test_flightgear SOURCES flightgear/test_protocol.cpp flightgear/test_bridge.cpp
               LIBS motioncue_flightgear)
