# fzt-bake: the fuzzy-texture baker's command line (texelgen/ bakes,
# interchange/ reads strand models and writes VDB). Its binary keeps the path
# the docs give, build/texelgen/fzt-bake, though its source sits above both
# libraries (common → texelgen → interchange → engine → tools).
add_executable(fzt-bake fzt_bake_main.cpp)
set_target_properties(fzt-bake PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/texelgen)
target_compile_definitions(fzt-bake PRIVATE VKHAIR_VERSION="${VKHAIR_VERSION_STRING}")
target_link_libraries(fzt-bake PRIVATE vkhair_texelgen vkhair_interchange vkhair_vdb CLI11::CLI11
                                       ZLIB::ZLIB vkhair_warnings)
