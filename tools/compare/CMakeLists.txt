# Compares two PNGs under a stated tolerance (golden tests), writing a diff image.
add_executable(vkhair-compare image_compare_main.cpp)
target_link_libraries(vkhair-compare PRIVATE vkhair_reference CLI11::CLI11 vkhair_warnings)
