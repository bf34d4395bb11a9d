add_library(motioncue_math INTERFACE)
target_include_directories(motioncue_math INTERFACE "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(motioncue_math INTERFACE Eigen3::Eigen)
