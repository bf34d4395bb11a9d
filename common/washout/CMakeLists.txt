# The parameter table is generated at build time from its declaration (configs/schema/washout.yaml)
# by a host tool of the project's own.
add_executable(motioncue-schema-gen schema_gen.cpp)
target_link_libraries(motioncue-schema-gen PRIVATE yaml-cpp motioncue_warnings)
set(MOTIONCUE_SCHEMA_FILE "${MOTIONCUE_CONFIG_DIR}/schema/washout.yaml")
set(MOTIONCUE_SCHEMA_TABLE "${CMAKE_CURRENT_BINARY_DIR}/generated/param_table.inc")
add_custom_command(
  OUTPUT "${MOTIONCUE_SCHEMA_TABLE}"
  COMMAND "${CMAKE_COMMAND}" -E make_directory "${CMAKE_CURRENT_BINARY_DIR}/generated"
  COMMAND motioncue-schema-gen "${MOTIONCUE_SCHEMA_FILE}" "${MOTIONCUE_SCHEMA_TABLE}"
  DEPENDS motioncue-schema-gen "${MOTIONCUE_SCHEMA_FILE}"
  COMMENT "Generating the washout parameter table from configs/schema/washout.yaml"
  VERBATIM)

add_library(motioncue_washout STATIC src/washout_filter.cpp src/param_schema.cpp
                                     src/param_limiter.cpp "${MOTIONCUE_SCHEMA_TABLE}")
target_include_directories(motioncue_washout PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include"
                           PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated")
target_link_libraries(motioncue_washout PUBLIC motioncue_math PRIVATE motioncue_warnings)
