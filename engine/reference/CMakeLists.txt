# The CPU reference renderer (`vkhair render --reference`, and the tests'
# independent computation) and image comparison.
add_library(vkhair_reference STATIC cpu_reference.cpp strand_reference.cpp)
target_include_directories(vkhair_reference PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/shaders)
target_link_libraries(vkhair_reference PUBLIC vkhair_scene vkhair_texelgen
                      PRIVATE vkhair_warnings Threads::Threads)
