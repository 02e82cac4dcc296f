# Scenes: the file format, cluster rings, the strand export and the scene
# set-up the renderer draws: no Vulkan. Above engine/frame/,
# engine/geometry/, engine/grooming/ and engine/light/; shared by the
# renderer, the CPU reference and the tests.
add_library(vkhair_scene STATIC
            scene.cpp scene_grow.cpp scene_drape.cpp scene_motion.cpp scene_write.cpp scene_animation.cpp
            cluster_geometry.cpp scene_setup.cpp
            strand_export.cpp close_up_strands.cpp strand_model_scene.cpp pbrt_scene.cpp)
target_include_directories(vkhair_scene PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/shaders)
target_link_libraries(vkhair_scene PUBLIC vkhair_light vkhair_motion vkhair_grooming vkhair_geometry vkhair_frame vkhair_common vkhair_texelgen
                      vkhair_interchange glm::glm
                      PRIVATE vkhair_warnings)
