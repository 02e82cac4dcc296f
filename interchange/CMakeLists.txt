add_library(vkhair_interchange STATIC
  lock_fit.cpp
  strand_files.cpp)
target_include_directories(vkhair_interchange PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vkhair_interchange PUBLIC vkhair_common vkhair_texelgen glm::glm
                      PRIVATE vkhair_warnings)
