add_library(vkhair_interchange STATIC
  file_axes.cpp
  lock_fit.cpp
  strand_files.cpp)
target_include_directories(vkhair_interchange PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vkhair_interchange PUBLIC vkhair_common vkhair_texelgen glm::glm
                      PRIVATE vkhair_warnings)

# OpenVDB output in its own library: its headers are slow to compile and it
# brings TBB, Blosc and Boost, which only the writers of .vdb files need.
list(APPEND CMAKE_MODULE_PATH /usr/lib/x86_64-linux-gnu/cmake/OpenVDB)
find_package(OpenVDB REQUIRED)
add_library(vkhair_vdb STATIC vdb_export.cpp)
target_include_directories(vkhair_vdb PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vkhair_vdb PUBLIC vkhair_common vkhair_texelgen glm::glm
                      PRIVATE OpenVDB::openvdb vkhair_warnings)
