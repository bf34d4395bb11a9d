# What the services share, in three libraries so that each executable links what it uses:
#  motioncue_service       the service's main and options, real time, conversions to and from
#                          the IDL, match watching, shared-memory reclaiming (every service);
#  motioncue_console_text  the instructor's text: the status bar, names matched, parameters
#                          described (the console);
#  motioncue_recorder      every topic to CSV (motioncue-record and motioncue-suite).
add_library(motioncue_service STATIC src/service.cpp src/realtime.cpp src/convert.cpp
                                     src/match_watch.cpp src/shm_reclaim.cpp src/udp_link.cpp src/serial_port.cpp)
add_library(motioncue::service ALIAS motioncue_service)
target_include_directories(motioncue_service PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_compile_definitions(motioncue_service PRIVATE
  MOTIONCUE_DEFAULT_CONFIG_DIR="${MOTIONCUE_CONFIG_DIR}")
target_link_libraries(motioncue_service PUBLIC motioncue_cli motioncue_dds motioncue_config
                      PRIVATE motioncue_files motioncue_warnings)

# What a flight source publishes (the flight stub, the FlightGear bridge).
add_library(motioncue_flight_outputs STATIC src/flight_outputs.cpp)
add_library(motioncue::flight_outputs ALIAS motioncue_flight_outputs)
target_link_libraries(motioncue_flight_outputs PUBLIC motioncue_service motioncue_offline
                      PRIVATE motioncue_text motioncue_warnings)

add_library(motioncue_console_text STATIC src/console_text.cpp src/stored_set.cpp)
add_library(motioncue::console_text ALIAS motioncue_console_text)
target_link_libraries(motioncue_console_text PUBLIC motioncue_service motioncue_washout
                      PRIVATE motioncue_files motioncue_text motioncue_warnings fmt::fmt)

add_library(motioncue_recorder STATIC src/recorder.cpp)
add_library(motioncue::recorder ALIAS motioncue_recorder)
target_link_libraries(motioncue_recorder PUBLIC motioncue_service
                      PRIVATE motioncue_offline motioncue_files motioncue_warnings)
