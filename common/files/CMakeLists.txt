add_library(motioncue_files STATIC src/read_file.cpp)
add_library(motioncue::files ALIAS motioncue_files)
target_include_directories(motioncue_files PUBLIC include)
target_link_libraries(motioncue_files PUBLIC motioncue_text PRIVATE motioncue_warnings)
