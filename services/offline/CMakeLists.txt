add_executable(motioncue-offline main.cpp)
target_link_libraries(motioncue-offline PRIVATE motioncue_offline motioncue_config motioncue_cli
                                                motioncue_warnings)
install(TARGETS motioncue-offline RUNTIME DESTINATION bin)

# The Objective Motion Cueing Test, with its plots (plot_omct.py, matplotlib).
add_executable(motioncue-omct omct_main.cpp)
target_link_libraries(motioncue-omct PRIVATE motioncue_offline motioncue_config motioncue_cli
                                             motioncue_warnings fmt::fmt)
target_compile_definitions(motioncue-omct PRIVATE
  MOTIONCUE_CONFIG_DIR="${MOTIONCUE_CONFIG_DIR}"
  MOTIONCUE_PLOT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/plot_omct.py")
install(TARGETS motioncue-omct RUNTIME DESTINATION bin)
