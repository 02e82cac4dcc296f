find_package(benchmark REQUIRED)
add_executable(texelgen_bench texelgen_bench.cpp)
target_link_libraries(texelgen_bench PRIVATE vkhair_texelgen benchmark::benchmark vkhair_warnings)

# Cluster growth on the head: distance structure built, and cached.
add_executable(growth_bench growth_bench.cpp)
target_link_libraries(growth_bench PRIVATE vkhair_scene benchmark::benchmark vkhair_warnings)
target_compile_definitions(growth_bench PRIVATE VKHAIR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Reading strand files (.hair).
add_executable(strand_io_bench strand_io_bench.cpp)
target_link_libraries(strand_io_bench PRIVATE vkhair_interchange benchmark::benchmark vkhair_warnings)

# One simulation step of grown clusters against the head.
add_executable(motion_bench motion_bench.cpp)
target_link_libraries(motion_bench PRIVATE vkhair_motion benchmark::benchmark vkhair_warnings)
target_compile_definitions(motion_bench PRIVATE VKHAIR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
