# The FlightGear bridge's core: its protocol and the resampling from frame rate to loop rate.
add_library(motioncue_flightgear STATIC src/protocol.cpp src/bridge.cpp)
add_library(motioncue::flightgear ALIAS motioncue_flightgear)
target_include_directories(motioncue_flightgear PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(motioncue_flightgear PUBLIC motioncue_math motioncue_offline PRIVATE motioncue_warnings)
