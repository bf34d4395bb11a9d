# Multi-process tests on loopback: each test its own DDS domain, readiness waits, timeouts, and
# every child stopped even when a test fails.
add_executable(test_suite test_suite.cpp)
target_link_libraries(test_suite PRIVATE motioncue_service motioncue_test_support motioncue_warnings)
add_dependencies(test_suite motioncue-flight motioncue-washout motioncue-actuators
                 motioncue-platform motioncue-supervisor motioncue-record motioncue-offline)
gtest_discover_tests(test_suite DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS integration)

add_executable(test_supervisory test_supervisory.cpp)
target_link_libraries(test_supervisory PRIVATE motioncue_service motioncue_test_support motioncue_warnings)
add_dependencies(test_supervisory motioncue-console motioncue-flight motioncue-washout motioncue-actuators
                 motioncue-platform motioncue-supervisor motioncue-record)
gtest_discover_tests(test_supervisory DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS integration)

add_executable(test_bus test_bus.cpp)
target_link_libraries(test_bus PRIVATE motioncue_dds motioncue_test_support motioncue_warnings)
gtest_discover_tests(test_bus DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120 LABELS integration)

add_executable(test_realtime test_realtime.cpp)
target_link_libraries(test_realtime PRIVATE motioncue_service motioncue_test_support motioncue_warnings)
add_dependencies(test_realtime motioncue-flight motioncue-washout motioncue-actuators
                 motioncue-platform motioncue-record)
# Each of these load tests sets its own load (two CPU hogs, or readers killed): never two at a
# time, which would be four hogs and two real-time suites on two cores.
gtest_discover_tests(test_realtime DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS integration
                     RESOURCE_LOCK realtime_load)

add_executable(test_computers test_computers.cpp)
target_link_libraries(test_computers PRIVATE motioncue_service motioncue_test_support motioncue_warnings)
add_dependencies(test_computers motioncue-flight motioncue-washout motioncue-actuators
                 motioncue-platform motioncue-supervisor motioncue-record)
gtest_discover_tests(test_computers DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS integration)

add_executable(test_security test_security.cpp)
target_link_libraries(test_security PRIVATE motioncue_service motioncue_test_support motioncue_warnings)
add_dependencies(test_security motioncue-console motioncue-flight motioncue-washout motioncue-actuators
                 motioncue-platform motioncue-supervisor motioncue-record)
gtest_discover_tests(test_security DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS integration)

add_executable(test_deploy test_deploy.cpp)
target_link_libraries(test_deploy PRIVATE motioncue_service motioncue_test_support motioncue_warnings)
add_dependencies(test_deploy motioncue-flight motioncue-washout motioncue-actuators
                 motioncue-platform motioncue-supervisor motioncue-record)
gtest_discover_tests(test_deploy DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120 LABELS integration)
