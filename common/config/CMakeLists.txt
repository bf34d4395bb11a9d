# Configuration files (YAML): parameter sets, geometry. File I/O lives here, never in the
# algorithm libraries.
add_library(motioncue_config STATIC src/yaml_util.cpp src/washout_yaml.cpp src/geometry_yaml.cpp src/scenario_yaml.cpp src/supervisor_yaml.cpp src/omct_yaml.cpp src/driver_yaml.cpp)
target_include_directories(motioncue_config PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(motioncue_config PUBLIC motioncue_washout motioncue_platform motioncue_offline motioncue_supervisor
                      PRIVATE yaml-cpp motioncue_files motioncue_warnings)
