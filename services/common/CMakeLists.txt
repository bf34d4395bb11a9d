add_library(motioncue_service STATIC src/service.cpp src/realtime.cpp src/convert.cpp src/recorder.cpp
                                     src/match_watch.cpp src/console_text.cpp src/shm_reclaim.cpp)
target_include_directories(motioncue_service PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_compile_definitions(motioncue_service PRIVATE
  MOTIONCUE_DEFAULT_CONFIG_DIR="${MOTIONCUE_CONFIG_DIR}")
target_link_libraries(motioncue_service PUBLIC motioncue_cli motioncue_dds motioncue_config motioncue_supervisor
                      PRIVATE motioncue_files motioncue_warnings)
