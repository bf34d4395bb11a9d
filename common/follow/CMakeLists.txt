# Which writer of a state a reader believes (one writer per state): plain C++, time passed in.
add_library(motioncue_follow STATIC src/single_writer.cpp)
add_library(motioncue::follow ALIAS motioncue_follow)
target_include_directories(motioncue_follow PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(motioncue_follow PRIVATE motioncue_warnings)
