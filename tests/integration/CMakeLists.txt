# Multi-process tests on loopback: each test its own DDS domain, readiness waits, timeouts, and
# every child stopped even when a test fails.

# integration_test(NAME [TIMEOUT S] [LOCK NAME] [SERIAL] [LIBS ...]): NAME.cpp against the service
# library, built after every executable it may start; SERIAL: no other test runs beside it.
function(integration_test name)
  cmake_parse_arguments(T "SERIAL" "TIMEOUT;LOCK" "LIBS" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  if(NOT T_LIBS)
    set(T_LIBS motioncue_service)
  endif()
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${T_LIBS} motioncue_test_support motioncue_warnings)
  add_dependencies(${name} motioncue-console motioncue-flight motioncue-washout motioncue-actuators
                   motioncue-platform motioncue-supervisor motioncue-record motioncue-offline
                   motioncue-bench motioncue-flightgear motioncue-suite motioncue-base-emulator
                   motioncue-station)
  set(props TIMEOUT ${T_TIMEOUT} LABELS integration)
  if(T_LOCK)
    list(APPEND props RESOURCE_LOCK ${T_LOCK})
  endif()
  if(T_SERIAL)
    list(APPEND props RUN_SERIAL TRUE)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${props})
endfunction()

integration_test(test_suite)
integration_test(test_supervisory)
integration_test(test_flightgear_loop)
# A real fgfs flight: FlightGear alone loads both cores for half a minute (scenery, shaders), so
# it runs by itself (SERIAL), with the real-time tests' lock.
integration_test(test_flightgear_live TIMEOUT 400 LOCK realtime_load SERIAL LIBS motioncue_service motioncue_flightgear)
integration_test(test_bus TIMEOUT 120 LIBS motioncue_dds)
# Each of these load tests sets its own load (two CPU hogs, or readers killed): never two at a
# time, which would be four hogs and two real-time suites on two cores. The computers' tests
# (the suite in network namespaces) take the same lock: with the hogs test beside one, a
# SCHED_FIFO 70 thread on each CPU was held up 99 to 100 ms three times in 20 s, and CI saw
# both tests' bases fault at the same moment.
# The load tests run alone (RUN_SERIAL): they load both cores on purpose, and a real-time suite of
# another test beside them (the console's) faulted with "servo loop stalled" twice at once in a
# ctest -j2 --repeat run here, while the hogs ran.
integration_test(test_realtime LOCK realtime_load SERIAL)
integration_test(test_computers LOCK realtime_load)
# The secured suite runs every real-time service too, at twice the CPU of an unsecured one: beside a
# computers' test (three suites in namespaces) its servo loop was held up past the watchdog once
# ("servo loop stalled", the flight 70 ms late) in a ctest -j2 --repeat run. It takes their lock.
integration_test(test_security LOCK realtime_load)
integration_test(test_deploy TIMEOUT 120)
integration_test(test_spoofing)
integration_test(test_motion_bases)
integration_test(test_station_web TIMEOUT 150 LIBS motioncue_service PkgConfig::CPP_HTTPLIB)
