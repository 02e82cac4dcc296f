find_package(GTest REQUIRED)
include(GoogleTest)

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

add_test(NAME fzt_bake_cli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/fzt_bake_cli_test.sh $<TARGET_FILE:fzt-bake>
          ${CMAKE_CURRENT_SOURCE_DIR}/data)

if(VKHAIR_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
