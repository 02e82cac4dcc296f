# Compares two images under a stated tolerance (golden tests), writing a diff
# image, or prints how alike two renders are (docs/fitting.md).
add_executable(vkhair-compare image_compare_main.cpp)
target_link_libraries(vkhair-compare PRIVATE vkhair_reference vkhair_common CLI11::CLI11 vkhair_warnings)
target_compile_definitions(vkhair-compare PRIVATE VKHAIR_VERSION="${VKHAIR_VERSION_STRING}")
