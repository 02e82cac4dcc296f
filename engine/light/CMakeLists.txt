# Light through hair, with no Vulkan: a density grid of the clusters, drapes'
# proxies, strands and meshes, and each voxel's transmittance to the lights
# (shadow_volume.h). Above engine/grooming/ (the clusters it splats), below
# engine/scene/ (which builds it for a prepared scene).
add_library(vkhair_light STATIC shadow_volume.cpp density_pyramid.cpp)
target_include_directories(vkhair_light PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/shaders)
target_link_libraries(vkhair_light PUBLIC vkhair_grooming vkhair_geometry vkhair_frame vkhair_common
                      vkhair_texelgen glm::glm PRIVATE vkhair_warnings)
