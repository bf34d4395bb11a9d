# One folder per executable. offline/ is the DDS-free runner of the whole chain; the others
# are the distributed suite's services and tools.
add_subdirectory(common)
add_subdirectory(offline)

function(motioncue_service name dir)
  add_executable(${name} ${dir}/main.cpp)
  target_link_libraries(${name} PRIVATE motioncue_service motioncue_files motioncue_warnings ${ARGN})
  install(TARGETS ${name} RUNTIME DESTINATION bin)
endfunction()

motioncue_service(motioncue-flight flight motioncue_flight_outputs)
motioncue_service(motioncue-flightgear flightgear motioncue_flightgear motioncue_flight_outputs)
motioncue_service(motioncue-washout washout motioncue_stages)
motioncue_service(motioncue-actuators actuators motioncue_stages)
motioncue_service(motioncue-platform platform motioncue_stages fmt::fmt)
motioncue_service(motioncue-supervisor supervisor motioncue_supervisor motioncue_files)
motioncue_service(motioncue-record record motioncue_recorder)
motioncue_service(motioncue-suite suite motioncue_recorder)
motioncue_service(motioncue-bench bench motioncue_offline)
motioncue_service(motioncue-console console motioncue_console_text motioncue_files fmt::fmt)
# The instructor station in a browser: cpp-httplib (Debian's, with OpenSSL) over station::Api.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPP_HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)
motioncue_service(motioncue-station station motioncue_station motioncue_console_text PkgConfig::CPP_HTTPLIB)
target_compile_definitions(motioncue-station PRIVATE
  MOTIONCUE_WEB_DIR="${CMAKE_CURRENT_SOURCE_DIR}/station/web")
install(DIRECTORY station/web/ DESTINATION share/motioncue/web)

# The FlightGear bridge's resampling figures (README): motioncue-fg-figures [RECORDING.fgrec].
add_executable(motioncue-fg-figures flightgear/figures.cpp)
target_link_libraries(motioncue-fg-figures PRIVATE motioncue_flightgear motioncue_stages motioncue_config
                                                   motioncue_warnings)
target_compile_definitions(motioncue-fg-figures PRIVATE MOTIONCUE_CONFIG_DIR="${MOTIONCUE_CONFIG_DIR}")

# A stand-in MOOG 6DOF2000E base (its side of the protocol), for users without hardware and tests.
add_executable(motioncue-base-emulator base-emulator/main.cpp base-emulator/controller.cpp)
target_link_libraries(motioncue-base-emulator PRIVATE motioncue_platform motioncue_cli motioncue_runtime
                                                      motioncue_config motioncue_warnings)
install(TARGETS motioncue-base-emulator RUNTIME DESTINATION bin)
