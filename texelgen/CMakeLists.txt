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
  PRIVATE vkhair_warnings ZLIB::ZLIB Threads::Threads)

# The fzt-bake tool drives this library and interchange/: it lives in
# tools/fzt_bake/, above both, so the folders layer without a cycle.
