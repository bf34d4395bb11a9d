# The stages of the chain as the services and the offline runner run them, each a core of plain
# C++ (no DDS, no clock): the step guard, the washout stage, the actuator stage.
add_library(motioncue_stages STATIC src/step_guard.cpp src/washout_stage.cpp
                                    src/actuator_stage.cpp src/platform_servo.cpp)
target_include_directories(motioncue_stages PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(motioncue_stages PUBLIC motioncue_math motioncue_washout motioncue_platform
                      PRIVATE motioncue_warnings)
