# Mesh and cluster geometry, with no Vulkan: glTF meshes (every range and
# index checked), their levels of detail, the exact signed distance to a mesh,
# and generalized cylinders. Above engine/frame/, below the scene.
find_package(embree 3 REQUIRED)
add_library(vkhair_geometry STATIC gltf_mesh.cpp mesh_lod.cpp mesh_distance.cpp
            generalized_cylinder.cpp)
target_include_directories(vkhair_geometry PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vkhair_geometry PUBLIC vkhair_frame vkhair_texelgen
                      PRIVATE vkhair_warnings TinyGLTF::TinyGLTF meshoptimizer::meshoptimizer embree)
