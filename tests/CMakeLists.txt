include(GoogleTest)

add_library(motioncue_test_support INTERFACE)
target_include_directories(motioncue_test_support INTERFACE "${CMAKE_CURRENT_SOURCE_DIR}/support")
target_compile_definitions(motioncue_test_support INTERFACE
  MOTIONCUE_CONFIG_DIR="${MOTIONCUE_CONFIG_DIR}"
  MOTIONCUE_BIN_DIR="${CMAKE_BINARY_DIR}/services"
  MOTIONCUE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(motioncue_test_support INTERFACE GTest::gtest GTest::gtest_main)

# motioncue_test(NAME LIBS... SOURCES...): one executable, every case its own ctest entry.
function(motioncue_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} motioncue_test_support motioncue_warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

add_subdirectory(unit)
add_subdirectory(behaviour)
add_subdirectory(integration)

# Formatting is part of the suite: every C++ source must match .clang-format.
find_program(CLANG_FORMAT clang-format)
if(CLANG_FORMAT)
  add_test(NAME clang_format
           COMMAND sh -c "git ls-files -co --exclude-standard '*.cpp' '*.hpp' | xargs ${CLANG_FORMAT} --dry-run --Werror"
           WORKING_DIRECTORY "${CMAKE_SOURCE_DIR}")
endif()

# The QoS profiles are XML that any tool (and another DDS vendor's) must be able to read.
find_program(XMLLINT xmllint REQUIRED)
add_test(NAME qos_xml_well_formed COMMAND ${XMLLINT} --noout "${CMAKE_SOURCE_DIR}/configs/qos/motioncue.xml")
# So must the FlightGear protocol (fgfs refuses a file that is not, and then sends nothing).
add_test(NAME flightgear_protocol_xml_well_formed
         COMMAND ${XMLLINT} --noout "${CMAKE_SOURCE_DIR}/configs/flightgear/motioncue.xml")

# The browser station in a real browser (headless Chromium, Selenium; deploy/run-tests.sh
# installs them): its own domain (82) and port (28082); every process stopped at the end.
find_program(CHROMEDRIVER chromedriver)
if(CHROMEDRIVER)
  file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/artefacts)  # its screenshots are kept there
  add_test(NAME StationBrowser.ThePageEngagesPlotsAndStopsTheBase
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/browser/station_browser.py
                   ${CMAKE_BINARY_DIR} 82 28082
                   --screenshot ${CMAKE_BINARY_DIR}/artefacts/station-browser.png)
  set_tests_properties(StationBrowser.ThePageEngagesPlotsAndStopsTheBase PROPERTIES
                       TIMEOUT 240 LABELS integration)
else()
  message(WARNING "chromedriver not found: the browser test is not run (deploy/run-tests.sh installs it)")
endif()
