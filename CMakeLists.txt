cmake_minimum_required(VERSION 3.25)
project(vkhair VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(VKHAIR_WERROR "Treat compiler warnings as errors (on in CI)" OFF)
option(VKHAIR_BUILD_TESTS "Build the unit tests" ON)
option(VKHAIR_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(VKHAIR_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(VKHAIR_FUZZ "Build the libFuzzer harnesses in fuzz/ (clang; implies VKHAIR_SANITIZE)" OFF)

if(VKHAIR_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "VKHAIR_FUZZ needs clang: configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  set(VKHAIR_SANITIZE ON)
  # Coverage feedback everywhere; only the harnesses link libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(VKHAIR_SANITIZE)
  # float-cast-overflow is not in GCC's "undefined": a double past an int's range
  # cast to it (a count from a file) is undefined behaviour it would not see.
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow
                      -fno-sanitize-recover=undefined,float-cast-overflow
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()

add_library(vkhair_warnings INTERFACE)
target_compile_options(vkhair_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wconversion -Wno-sign-conversion -Wnon-virtual-dtor
                       # Vulkan structs are set up as VkFoo x{VK_STRUCTURE_TYPE_FOO}: the rest is zero.
                       -Wno-missing-field-initializers)
if(VKHAIR_WERROR)
  target_compile_options(vkhair_warnings INTERFACE -Werror)
endif()

find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(ZLIB REQUIRED)
find_package(CLI11 REQUIRED)
find_package(glm REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(meshoptimizer REQUIRED)
# Images: PNG through libstb, EXR through OpenEXR. Not OpenImageIO: it loads
# some 250 shared libraries (OpenCV, GDAL, codecs), 0.26 s of every process's
# start on this machine, for the two formats vkhair writes.
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
pkg_check_modules(OPENEXR REQUIRED IMPORTED_TARGET OpenEXR)
pkg_check_modules(JSONCPP REQUIRED IMPORTED_TARGET jsoncpp)

# The revision --version reports. CMake configures again whenever HEAD or
# the branch it names moves (a commit, a checkout), so a build never
# reports the revision it was first configured at.
execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE VKHAIR_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT VKHAIR_GIT_REVISION)
  set(VKHAIR_GIT_REVISION unknown)
endif()
execute_process(COMMAND git rev-parse --absolute-git-dir WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE git_dir OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
execute_process(COMMAND git symbolic-ref -q HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE git_branch OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(git_dir)
  foreach(path HEAD packed-refs ${git_branch})
    if(EXISTS "${git_dir}/${path}")
      set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${git_dir}/${path}")
    endif()
  endforeach()
endif()
set(VKHAIR_VERSION_STRING "${PROJECT_VERSION} (git ${VKHAIR_GIT_REVISION})")

add_subdirectory(common)
add_subdirectory(texelgen)
add_subdirectory(interchange)
add_subdirectory(shaders)
add_subdirectory(engine)
add_subdirectory(tools/compare)
add_subdirectory(tools/fzt_bake)

if(VKHAIR_FUZZ)
  add_subdirectory(fuzz)
endif()

if(VKHAIR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
