# Behaviour through the executables and the parameter interface.
motioncue_test(test_offline_runner SOURCES test_offline_runner.cpp LIBS motioncue_offline motioncue_config)
add_dependencies(test_offline_runner motioncue-offline)
motioncue_test(test_no_bump SOURCES test_no_bump.cpp LIBS motioncue_washout motioncue_offline motioncue_config)
motioncue_test(test_omct_tool SOURCES test_omct_tool.cpp LIBS motioncue_offline motioncue_config)
add_dependencies(test_omct_tool motioncue-omct motioncue-offline)
motioncue_test(test_check SOURCES test_check.cpp)
add_dependencies(test_check motioncue-platform motioncue-flight motioncue-flightgear motioncue-washout motioncue-actuators
                 motioncue-supervisor motioncue-record motioncue-console motioncue-suite
                 motioncue-bench)
motioncue_test(test_sweep SOURCES test_sweep.cpp)
add_dependencies(test_sweep motioncue-offline)
motioncue_test(test_base_emulator SOURCES test_base_emulator.cpp LIBS motioncue_platform motioncue_service)
add_dependencies(test_base_emulator motioncue-base-emulator)
