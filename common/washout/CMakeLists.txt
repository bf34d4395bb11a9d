add_library(motioncue_washout STATIC src/washout_filter.cpp src/param_schema.cpp
                                     src/param_limiter.cpp)
target_include_directories(motioncue_washout PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(motioncue_washout PUBLIC motioncue_math PRIVATE motioncue_warnings)
