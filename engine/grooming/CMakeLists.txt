# Grooming, with no Vulkan and no files: the hair a scene describes
# (groom.h: attributes, clusters, grow and drape rules) and the passes that
# turn rules into hair on a mesh: cluster growth (roots, surface-following
# paths, ties, braids), cloth drapes and their shells. Above engine/geometry/,
# below engine/scene/ (which parses the rules out of scene files).
add_library(vkhair_grooming STATIC cluster_growth.cpp growth_roots.cpp cloth_drape.cpp drape_shell.cpp)
target_include_directories(vkhair_grooming PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/shaders)
target_link_libraries(vkhair_grooming PUBLIC vkhair_geometry vkhair_frame vkhair_common glm::glm
                      PRIVATE vkhair_warnings)
