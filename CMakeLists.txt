# Mortar: a RenderMan-style shading language compiler and batched runtime.
cmake_minimum_required(VERSION 3.25)
project(Mortar VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MORTAR_WERROR "Treat warnings as errors" OFF)
option(MORTAR_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MORTAR_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(MORTAR_BENCH "Build benchmarks" ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

add_compile_options(-Wall -Wextra)
# The VM and native shaders must round alike: no fused multiply-add contraction (rsl_math.h).
# No errno or trap semantics for math calls lets GCC vectorise floor, mod, smoothstep and the like
# across lanes; results are unchanged (IEEE rounding and NaN handling stay as they are).
add_compile_options(-ffp-contract=off -fno-math-errno -fno-trapping-math)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 reports std::string assignment as overlapping memcpy at -O2 (a known false positive).
  add_compile_options(-Wno-restrict)
endif()
if(MORTAR_WERROR)
  add_compile_options(-Werror)
endif()
if(MORTAR_FUZZ)
  # Everything is instrumented for coverage; only the fuzz targets link libFuzzer's main.
  # A UBSan report stops the run (as an ASan one does), so libFuzzer keeps the input that caused it.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(MORTAR_SANITIZE)
  # GCC's maybe-uninitialized analysis reports false positives under the sanitizers' instrumentation.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer
                      $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(glm REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenImageIO REQUIRED)
find_package(GTest REQUIRED)
if(MORTAR_BENCH)
  find_package(benchmark REQUIRED)
endif()
find_program(RE2C_EXECUTABLE re2c REQUIRED)
find_package(BISON 3.8 REQUIRED)

enable_testing()
include(GNUInstallDirs)

add_subdirectory(compiler)
add_subdirectory(runtime)
add_subdirectory(tools)
add_subdirectory(api)
add_subdirectory(tests)
if(MORTAR_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(MORTAR_BENCH)
  add_subdirectory(bench)
endif()
