# Performance is measured here, never asserted in tests. See README "Figures".
add_executable(motioncue-benchmarks bench_washout.cpp bench_offline.cpp bench_platform.cpp bench_flightgear.cpp)
target_link_libraries(motioncue-benchmarks PRIVATE motioncue_washout motioncue_platform motioncue_offline motioncue_config motioncue_flightgear
                      benchmark::benchmark benchmark::benchmark_main motioncue_warnings)
target_include_directories(motioncue-benchmarks PRIVATE "${CMAKE_SOURCE_DIR}/tests/support")
target_compile_definitions(motioncue-benchmarks PRIVATE MOTIONCUE_CONFIG_DIR="${MOTIONCUE_CONFIG_DIR}")
# A latency tool (needs SCHED_FIFO): a real-time writer beside a thread asking for match counts.
add_executable(motioncue-write-holdup write_holdup.cpp)
target_link_libraries(motioncue-write-holdup PRIVATE motioncue_dds motioncue_warnings)
target_compile_definitions(motioncue-write-holdup PRIVATE MOTIONCUE_CONFIG_DIR="${MOTIONCUE_CONFIG_DIR}")
