# Hair that moves, with no Vulkan: clusters simulated as guide curves
# (cluster_dynamics.h). Above engine/grooming/ (the clusters) and
# engine/geometry/ (the head they stay out of).
add_library(vkhair_motion STATIC cluster_dynamics.cpp keyframes.cpp)
target_include_directories(vkhair_motion PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/shaders)
target_link_libraries(vkhair_motion PUBLIC vkhair_grooming vkhair_geometry glm::glm PRIVATE vkhair_warnings)
