# The process runtime: the monotonic clock, absolute-deadline sleeps, shutdown on signals. For
# the services and their tools (no DDS, no algorithm: the algorithms take time as an argument).
add_library(motioncue_runtime STATIC src/runtime.cpp)
add_library(motioncue::runtime ALIAS motioncue_runtime)
target_include_directories(motioncue_runtime PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(motioncue_runtime PRIVATE motioncue_warnings)
