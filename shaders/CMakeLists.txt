# Compiles every shader to SPIR-V in the build folder at build time, with
# glslc depfiles so that edits to included headers rebuild their users.
find_program(GLSLC glslc REQUIRED)
set(VKHAIR_SHADER_SOURCES
  slice.comp cluster_slice.comp mesh.vert mesh.frag hair_append.vert hair_append.frag resolve.comp resolve_sort.comp
  accumulate.comp
  strand_append.vert
  baseline_fill.vert baseline_fill.frag)
set(VKHAIR_SHADER_OUT ${CMAKE_BINARY_DIR}/shaders)
set(spvs)
foreach(src ${VKHAIR_SHADER_SOURCES})
  set(out ${VKHAIR_SHADER_OUT}/${src}.spv)
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${VKHAIR_SHADER_OUT}
    COMMAND ${GLSLC} --target-env=vulkan1.3 -O -Werror -I ${CMAKE_CURRENT_SOURCE_DIR}
            -MD -MF ${out}.d -o ${out} ${CMAKE_CURRENT_SOURCE_DIR}/${src}
    DEPENDS ${src}
    DEPFILE ${out}.d
    COMMENT "glslc ${src}")
  list(APPEND spvs ${out})
endforeach()
add_custom_target(vkhair_shaders ALL DEPENDS ${spvs})
set(VKHAIR_SHADER_DIR ${VKHAIR_SHADER_OUT} PARENT_SCOPE)
