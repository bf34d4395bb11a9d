# One folder per executable. offline/ is the DDS-free runner of the whole chain.
add_subdirectory(offline)
