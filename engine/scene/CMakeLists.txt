# Scenes, clusters, growth, glTF meshes, camera and frame set-up: no Vulkan.
# Shared by the renderer, the CPU reference and the tests.
find_package(embree 3 REQUIRED)
add_library(vkhair_render_common STATIC camera.cpp generalized_cylinder.cpp render_settings.cpp
            rgba_image.cpp scene.cpp scene_grow.cpp scene_drape.cpp scene_write.cpp gltf_mesh.cpp cluster_growth.cpp growth_roots.cpp cluster_geometry.cpp
            mesh_lod.cpp mesh_distance.cpp scene_setup.cpp shadow_volume.cpp cloth_drape.cpp drape_shell.cpp
            strand_export.cpp strand_model_scene.cpp)
target_include_directories(vkhair_render_common PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/shaders)
target_link_libraries(vkhair_render_common PUBLIC vkhair_common vkhair_texelgen vkhair_interchange glm::glm
                      PRIVATE vkhair_warnings PkgConfig::OIIO TinyGLTF::TinyGLTF
                      meshoptimizer::meshoptimizer embree)
