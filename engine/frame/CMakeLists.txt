# What a frame is, with no Vulkan: the camera (its planes fitted to what it
# sees), the render settings the renderer and the CPU reference take, and
# RGBA images in and out (PNG, EXR). The bottom of the engine's libraries.
add_library(vkhair_frame STATIC camera.cpp render_settings.cpp rgba_image.cpp)
target_include_directories(vkhair_frame PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/shaders)
target_link_libraries(vkhair_frame PUBLIC vkhair_common glm::glm PRIVATE vkhair_warnings PkgConfig::OPENEXR)
