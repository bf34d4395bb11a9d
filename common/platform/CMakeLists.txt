add_library(motioncue_platform STATIC src/geometry.cpp src/kinematics.cpp src/actuator_limiter.cpp
                                      src/actuator_transform.cpp src/profile.cpp src/motion_base.cpp
                                      src/reference.cpp
                                      src/workspace.cpp src/moog6dof2000e.cpp src/moog_driver.cpp src/template_driver.cpp
                                      src/frame_template.cpp src/head_cues.cpp)
target_include_directories(motioncue_platform PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(motioncue_platform PUBLIC motioncue_math PRIVATE motioncue_warnings)
# The platform's arithmetic never reads errno: without it GCC packs square roots two to an SSE2
# instruction (results are the same: sqrt is correctly rounded either way).
target_compile_options(motioncue_platform PRIVATE -fno-math-errno)
