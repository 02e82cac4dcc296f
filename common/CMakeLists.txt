add_library(vkhair_common STATIC
  atomic_file.cpp
  budget.cpp
  json_doc.cpp
  png_file.cpp
  progress.cpp
  spelling.cpp
  tool_main.cpp
  result.cpp)
target_include_directories(vkhair_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vkhair_common PUBLIC PkgConfig::JSONCPP PRIVATE vkhair_warnings PkgConfig::STB)
