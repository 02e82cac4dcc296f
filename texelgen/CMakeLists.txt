add_library(vkhair_texelgen STATIC
  baker.cpp
  cardinal_spline.cpp
  cubic_solver.cpp
  fuzzy_texture.cpp
  fzt_file.cpp
  marching_cells.cpp
  poisson_disk.cpp
  preview.cpp
  recipe.cpp
  strand_growth.cpp
  texel_volume.cpp)
target_include_directories(vkhair_texelgen PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vkhair_texelgen
  PUBLIC vkhair_common glm::glm
  PRIVATE vkhair_warnings ZLIB::ZLIB PkgConfig::OIIO Threads::Threads)

add_executable(fzt-bake fzt_bake_main.cpp)
target_compile_definitions(fzt-bake PRIVATE VKHAIR_VERSION="${VKHAIR_VERSION_STRING}")
target_link_libraries(fzt-bake PRIVATE vkhair_texelgen vkhair_interchange vkhair_vdb CLI11::CLI11 ZLIB::ZLIB vkhair_warnings)
