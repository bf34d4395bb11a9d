# Offline support: tracks, built-in scenarios, CSV in and out, the offline runner's chain.
add_library(motioncue_offline STATIC src/csv.cpp src/track.cpp src/runner.cpp src/flight_scenarios.cpp
                                     src/freeze.cpp src/omct.cpp src/flight_player.cpp
                                     src/cue_metrics.cpp)
target_include_directories(motioncue_offline PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(motioncue_offline PUBLIC motioncue_washout motioncue_platform PRIVATE motioncue_stages motioncue_files motioncue_warnings)
