configure_file(version.hpp.in "${CMAKE_CURRENT_BINARY_DIR}/include/motioncue/cli/version.hpp" @ONLY)
add_library(motioncue_cli STATIC src/args.cpp)
target_include_directories(motioncue_cli PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include"
                                                "${CMAKE_CURRENT_BINARY_DIR}/include")
target_link_libraries(motioncue_cli PRIVATE yaml-cpp motioncue_files motioncue_warnings)
