# Outside text made safe to show: bounded, printable, escaped (header-only).
add_library(motioncue_text INTERFACE)
add_library(motioncue::text ALIAS motioncue_text)
target_include_directories(motioncue_text INTERFACE "${CMAKE_CURRENT_SOURCE_DIR}/include")
