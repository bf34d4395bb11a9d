add_executable(motioncue-offline main.cpp)
target_link_libraries(motioncue-offline PRIVATE motioncue_offline motioncue_config motioncue_cli
                                                motioncue_warnings)
install(TARGETS motioncue-offline RUNTIME DESTINATION bin)
