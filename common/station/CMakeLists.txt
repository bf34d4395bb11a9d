# The browser station's HTTP API (issue 26): DDS-free, tested without a network.
find_package(nlohmann_json 3.11 REQUIRED)
add_library(motioncue_station STATIC src/api.cpp)
target_include_directories(motioncue_station PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(motioncue_station PUBLIC nlohmann_json::nlohmann_json motioncue_washout
                      PRIVATE motioncue_warnings)
