add_library(vkhair_interchange STATIC
  strand_files.cpp)
target_include_directories(vkhair_interchange PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vkhair_interchange PUBLIC vkhair_common glm::glm PRIVATE vkhair_warnings)
