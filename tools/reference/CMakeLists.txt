add_library(vkhair_reference STATIC cpu_reference.cpp)
target_include_directories(vkhair_reference PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vkhair_reference PUBLIC vkhair_render_common vkhair_texelgen
                      PRIVATE vkhair_warnings Threads::Threads)

# Compares two PNGs under a stated tolerance (golden tests), writing a diff image.
add_executable(vkhair-compare image_compare_main.cpp)
target_link_libraries(vkhair-compare PRIVATE vkhair_reference CLI11::CLI11 vkhair_warnings)
