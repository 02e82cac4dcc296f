# libFuzzer harnesses (-DVKHAIR_FUZZ=ON with clang; the whole build then gets
# AddressSanitizer and UndefinedBehaviorSanitizer). tools/fuzz.sh runs one.
foreach(target scene export recipe gltf fzt strands image)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
# The scene harnesses share a mutator over the parsed document.
target_sources(fuzz_scene PRIVATE scene_mutator.cpp)
target_sources(fuzz_export PRIVATE scene_mutator.cpp)
target_link_libraries(fuzz_scene PRIVATE vkhair_scene)
target_link_libraries(fuzz_export PRIVATE vkhair_scene)
target_link_libraries(fuzz_recipe PRIVATE vkhair_texelgen)
target_link_libraries(fuzz_gltf PRIVATE vkhair_scene)
target_link_libraries(fuzz_fzt PRIVATE vkhair_texelgen)
target_link_libraries(fuzz_strands PRIVATE vkhair_interchange)
target_link_libraries(fuzz_image PRIVATE vkhair_frame)
