# Behaviour through the executables and the parameter interface.
motioncue_test(test_offline_runner SOURCES test_offline_runner.cpp LIBS motioncue_offline motioncue_config)
add_dependencies(test_offline_runner motioncue-offline)
