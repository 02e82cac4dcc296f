# Strands in, the hybrid out (vkhair fit): no Vulkan.
add_library(vkhair_fit STATIC strand_clustering.cpp cylinder_fit.cpp hair_fit.cpp fitted_scene.cpp)
target_include_directories(vkhair_fit PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/shaders)
target_link_libraries(vkhair_fit PUBLIC vkhair_scene vkhair_texelgen vkhair_interchange
                      PRIVATE vkhair_warnings Threads::Threads)
