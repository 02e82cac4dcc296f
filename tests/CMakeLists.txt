find_package(GTest REQUIRED)
include(GoogleTest)

# One binary a library, named after it; only engine_tests needs a device.
add_executable(common_tests budget_test.cpp tool_main_test.cpp)
target_link_libraries(common_tests PRIVATE vkhair_common GTest::gtest_main vkhair_warnings)
gtest_discover_tests(common_tests DISCOVERY_TIMEOUT 60)

add_executable(texelgen_tests
  cardinal_spline_test.cpp
  cubic_solver_test.cpp
  poisson_disk_test.cpp
  marching_cells_test.cpp
  texel_volume_test.cpp
  fzt_file_test.cpp
  recipe_test.cpp
  bake_test.cpp)
target_link_libraries(texelgen_tests PRIVATE vkhair_texelgen GTest::gtest_main ZLIB::ZLIB vkhair_warnings)
gtest_discover_tests(texelgen_tests DISCOVERY_TIMEOUT 60)

add_executable(interchange_tests strand_files_test.cpp)
target_link_libraries(interchange_tests PRIVATE vkhair_interchange vkhair_vdb GTest::gtest_main vkhair_warnings)
gtest_discover_tests(interchange_tests DISCOVERY_TIMEOUT 60)

# engine/frame and engine/geometry.
add_executable(geometry_tests rgba_image_test.cpp render_settings_test.cpp mesh_lod_test.cpp
               gltf_reader_test.cpp gltf_animation_test.cpp)
target_link_libraries(geometry_tests PRIVATE vkhair_geometry GTest::gtest_main vkhair_warnings)
target_compile_definitions(geometry_tests PRIVATE VKHAIR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(geometry_tests DISCOVERY_TIMEOUT 60)

# engine/grooming: growth on a mesh (drapes are tested through scenes, below).
add_executable(grooming_tests mesh_growth_test.cpp)
target_link_libraries(grooming_tests PRIVATE vkhair_grooming GTest::gtest_main vkhair_warnings)
target_compile_definitions(grooming_tests PRIVATE VKHAIR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(grooming_tests DISCOVERY_TIMEOUT 60)

# engine/motion: clusters that move.
add_executable(motion_tests cluster_dynamics_test.cpp keyframes_test.cpp)
target_link_libraries(motion_tests PRIVATE vkhair_motion GTest::gtest_main vkhair_warnings)
gtest_discover_tests(motion_tests DISCOVERY_TIMEOUT 60)

# engine/light: light through hair.
add_executable(light_tests shadow_volume_test.cpp density_pyramid_test.cpp)
target_link_libraries(light_tests PRIVATE vkhair_light GTest::gtest_main vkhair_warnings)
gtest_discover_tests(light_tests DISCOVERY_TIMEOUT 60)

add_executable(scene_tests generalized_cylinder_test.cpp scene_test.cpp scene_setup_test.cpp strand_export_test.cpp close_up_strands_test.cpp
               scene_motion_test.cpp
               cloth_drape_test.cpp)
target_link_libraries(scene_tests PRIVATE vkhair_scene GTest::gtest_main vkhair_warnings)
target_compile_definitions(scene_tests PRIVATE VKHAIR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(scene_tests DISCOVERY_TIMEOUT 60)

# What the renderer plans and computes on the CPU: buckets, cluster level of
# detail, statistics, the texture atlas, the shading formulas. No device.
add_executable(hair_planning_tests hair_planning_test.cpp hair_shading_test.cpp volume_atlas_test.cpp)
target_link_libraries(hair_planning_tests PRIVATE vkhair_hair_planning vkhair_engine GTest::gtest_main vkhair_warnings)
gtest_discover_tests(hair_planning_tests DISCOVERY_TIMEOUT 60)

add_executable(fit_tests hair_fit_test.cpp)
target_link_libraries(fit_tests PRIVATE vkhair_fit GTest::gtest_main vkhair_warnings)
gtest_discover_tests(fit_tests DISCOVERY_TIMEOUT 60)

# GPU tests (engine_fixture.h: one lavapipe device, validation on).
add_executable(engine_tests engine_reference_test.cpp engine_lists_test.cpp engine_mesh_test.cpp
               engine_cluster_test.cpp engine_strand_test.cpp engine_progressive_test.cpp
               engine_upload_test.cpp)
target_link_libraries(engine_tests PRIVATE vkhair_engine vkhair_reference GTest::gtest_main vkhair_warnings)
target_compile_definitions(engine_tests PRIVATE VKHAIR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Lavapipe only, so golden images do not depend on which GPU a machine has.
set(VKHAIR_TEST_ENV
  "VK_ICD_FILENAMES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json"
  "MESA_VK_IGNORE_CONFORMANCE_WARNING=1"
  "VKHAIR_SHADER_DIR=${VKHAIR_SHADER_DIR}")
if(VKHAIR_SANITIZE)
  # Tests that load the Vulkan driver: AddressSanitizer and UBSan on, leak
  # checking off. Lavapipe's JIT-compiled shader code allocates from frames
  # that belong to no module, so no LeakSanitizer suppression can name them
  # (tried: a suppressions file of Mesa/LLVM libraries matches none of its
  # reports). The tests without Vulkan (every binary but engine_tests: every
  # reader, growth, planning) keep leak checking.
  list(APPEND VKHAIR_TEST_ENV "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1"
       "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
endif()
gtest_discover_tests(engine_tests DISCOVERY_TIMEOUT 60)
# The environment is set after discovery, on the list of names it made:
# gtest_discover_tests' PROPERTIES flatten a list value, so that only the
# first variable of VKHAIR_TEST_ENV would reach the tests.
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/engine_tests_env.cmake CONTENT
     "set_tests_properties(\${engine_tests_TESTS} PROPERTIES ENVIRONMENT \"${VKHAIR_TEST_ENV}\")\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_BINARY_DIR}/engine_tests_env.cmake)

# The cases are listed once, in golden/cases.sh (the test script and the
# update script source it): each "NAME|..." entry becomes a test.
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/golden/cases.sh golden_lines REGEX "^  \"[a-z0-9_]+\\|")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/golden/cases.sh)
set(golden_names)
foreach(line ${golden_lines})
  string(REGEX REPLACE "^  \"([a-z0-9_]+)\\|.*" "\\1" name "${line}")
  list(APPEND golden_names ${name})
endforeach()
list(LENGTH golden_names golden_count)
if(golden_count LESS 10)
  message(FATAL_ERROR "tests/golden/cases.sh: found ${golden_count} golden cases; is the list's format changed?")
endif()
foreach(golden ${golden_names})
  add_test(NAME golden_${golden}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/golden/run_golden.sh ${golden}
            $<TARGET_FILE:fzt-bake> $<TARGET_FILE:vkhair> $<TARGET_FILE:vkhair-compare>
            ${CMAKE_CURRENT_BINARY_DIR}/test-output/golden)
  set_tests_properties(golden_${golden} PROPERTIES ENVIRONMENT "${VKHAIR_TEST_ENV}")
endforeach()

add_test(NAME readme_commands
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/readme_test.sh ${PROJECT_SOURCE_DIR}
          $<TARGET_FILE:vkhair> $<TARGET_FILE:fzt-bake>)
set_tests_properties(readme_commands PROPERTIES ENVIRONMENT "${VKHAIR_TEST_ENV}")

add_test(NAME vkhair_cli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/vkhair_cli_test.sh $<TARGET_FILE:vkhair>
          $<TARGET_FILE:fzt-bake>)
set_tests_properties(vkhair_cli PROPERTIES ENVIRONMENT "${VKHAIR_TEST_ENV}")

add_test(NAME vkhair_view
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/vkhair_view_test.sh $<TARGET_FILE:vkhair>
          $<TARGET_FILE:vkhair-compare> ${PROJECT_SOURCE_DIR}/scenes)
set_tests_properties(vkhair_view PROPERTIES ENVIRONMENT "${VKHAIR_TEST_ENV}")

add_test(NAME vkhair_compare_cli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/vkhair_compare_test.sh
          $<TARGET_FILE:vkhair-compare> ${CMAKE_CURRENT_SOURCE_DIR}/golden)

add_test(NAME fzt_bake_cli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/fzt_bake_cli_test.sh $<TARGET_FILE:fzt-bake>
          ${CMAKE_CURRENT_SOURCE_DIR}/data)

if(VKHAIR_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

# The Blender add-on (tools/blender/vkhair_io.py): a round trip headless, or
# skipped saying why where Blender is not installed.
add_test(NAME blender_addon
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/blender/run_blender_test.sh
          ${CMAKE_CURRENT_SOURCE_DIR}/data/strand_lock.hair)
set_tests_properties(blender_addon PROPERTIES SKIP_RETURN_CODE 77)
