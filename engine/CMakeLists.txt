find_package(Vulkan REQUIRED)

# Frame set-up, camera and image output: no Vulkan, shared with the CPU reference.
add_library(vkhair_render_common STATIC camera.cpp generalized_cylinder.cpp render_settings.cpp
            rgba_image.cpp scene.cpp gltf_mesh.cpp cluster_growth.cpp
            cluster_geometry.cpp)
target_include_directories(vkhair_render_common PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/shaders)
target_link_libraries(vkhair_render_common PUBLIC vkhair_common vkhair_texelgen glm::glm
                      PRIVATE vkhair_warnings PkgConfig::OIIO TinyGLTF::TinyGLTF)

add_library(vkhair_engine STATIC device.cpp gpu_resources.cpp hair_renderer.cpp scene_setup.cpp
            vk_check.cpp)
target_include_directories(vkhair_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vkhair_engine PUBLIC vkhair_render_common vkhair_texelgen Vulkan::Vulkan
                      PRIVATE vkhair_warnings)
target_compile_definitions(vkhair_engine PRIVATE VKHAIR_DEFAULT_SHADER_DIR="${VKHAIR_SHADER_DIR}")
add_dependencies(vkhair_engine vkhair_shaders)

find_package(glfw3 REQUIRED)
add_library(vkhair_viewer STATIC viewer.cpp)
target_link_libraries(vkhair_viewer PUBLIC vkhair_engine PRIVATE glfw vkhair_warnings)

add_executable(vkhair vkhair_main.cpp)
target_link_libraries(vkhair PRIVATE vkhair_engine vkhair_viewer vkhair_reference CLI11::CLI11
                      vkhair_warnings)
