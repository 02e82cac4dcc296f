find_package(Vulkan REQUIRED)

add_subdirectory(frame)
add_subdirectory(geometry)
add_subdirectory(grooming)
add_subdirectory(light)
add_subdirectory(motion)
add_subdirectory(scene)
add_subdirectory(reference)
add_subdirectory(fit)

# What the renderer plans on the CPU (buckets, cluster level of detail,
# statistics): Vulkan-free, unit-tested without a device.
add_library(vkhair_hair_planning STATIC hair/bucket_plan.cpp hair/cluster_lod.cpp hair/frame_stats.cpp)
target_include_directories(vkhair_hair_planning PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/shaders)
target_link_libraries(vkhair_hair_planning PUBLIC vkhair_scene PRIVATE vkhair_warnings)

# The Vulkan side: vk/ (device, resources, pipelines, timers) and hair/ (the
# renderer and its passes).
add_library(vkhair_engine STATIC
  vk/device.cpp vk/gpu_resources.cpp vk/gpu_timer.cpp vk/pipeline.cpp vk/vk_check.cpp
  hair/accumulate_pass.cpp hair/append_pass.cpp hair/frame_targets.cpp hair/hair_renderer.cpp hair/hair_textures.cpp hair/mesh_pass.cpp
  hair/resolve_pass.cpp hair/slice_passes.cpp
  bench/baseline_fill.cpp)
target_include_directories(vkhair_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vkhair_engine PUBLIC vkhair_hair_planning vkhair_scene vkhair_texelgen Vulkan::Vulkan meshoptimizer::meshoptimizer
                      PRIVATE vkhair_warnings)
target_compile_definitions(vkhair_engine PRIVATE VKHAIR_DEFAULT_SHADER_DIR="${VKHAIR_SHADER_DIR}")
add_dependencies(vkhair_engine vkhair_shaders)

find_package(glfw3 REQUIRED)
# Dear ImGui's GLFW and Vulkan backends, compiled from the sources that
# Debian's libimgui-dev ships (not vendored).
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
set(IMGUI_BACKENDS /usr/share/doc/libimgui-dev/examples/backends)
add_library(vkhair_imgui_backends STATIC ${IMGUI_BACKENDS}/imgui_impl_glfw.cpp
            ${IMGUI_BACKENDS}/imgui_impl_vulkan.cpp)
target_include_directories(vkhair_imgui_backends PUBLIC /usr/include/imgui/backends)
target_link_libraries(vkhair_imgui_backends PUBLIC PkgConfig::IMGUI glfw Vulkan::Vulkan)

add_library(vkhair_viewer STATIC viewer/viewer.cpp viewer/window.cpp viewer/swapchain.cpp
            viewer/ui_layer.cpp viewer/presenter.cpp viewer/orbit_control.cpp viewer/panel.cpp
            viewer/scene_editor.cpp)
target_link_libraries(vkhair_viewer PUBLIC vkhair_engine PRIVATE vkhair_imgui_backends glfw
                      vkhair_warnings)

add_executable(vkhair vkhair_main.cpp cli/cli_common.cpp cli/render_command.cpp cli/render_frames.cpp cli/bench_command.cpp
               cli/view_command.cpp cli/drape_command.cpp cli/export_command.cpp
               cli/devices_command.cpp cli/fit_command.cpp cli/render_flags.cpp cli/render_options.cpp)
target_compile_definitions(vkhair PRIVATE VKHAIR_VERSION="${VKHAIR_VERSION_STRING}")
target_link_libraries(vkhair PRIVATE vkhair_fit vkhair_engine vkhair_viewer vkhair_reference vkhair_vdb CLI11::CLI11
                      vkhair_warnings)
