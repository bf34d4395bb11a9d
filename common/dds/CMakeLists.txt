# DDS support for the services (Fast DDS 2.9): participants from XML profiles, typed readers
# and writers, the credential checks. Support only: algorithms never see DDS.
add_library(motioncue_dds STATIC src/participant.cpp src/credentials.cpp src/fastdds_log.cpp)
add_library(motioncue::dds ALIAS motioncue_dds)
target_include_directories(motioncue_dds PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(motioncue_dds PUBLIC motioncue_idl motioncue_follow motioncue_runtime fastrtps fastcdr Threads::Threads
                      PRIVATE motioncue_files motioncue_warnings OpenSSL::Crypto tinyxml2::tinyxml2)
