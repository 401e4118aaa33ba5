# Unit tests (GoogleTest) for the compiler, and the lecture's shader as written.
add_executable(compiler_tests
  compiler/lexer_test.cpp
  compiler/preprocess_test.cpp
  compiler/parser_test.cpp
  compiler/typecheck_test.cpp
  compiler/diagnostics_test.cpp
  compiler/bad_input_test.cpp
  compiler/bandlimit_test.cpp
  lecture/lecture_test.cpp)
target_link_libraries(compiler_tests PRIVATE mortar_compiler GTest::gtest GTest::gtest_main)
target_include_directories(compiler_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(compiler_tests PRIVATE
  MORTAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MORTAR_SLC="$<TARGET_FILE:slc>")
add_dependencies(compiler_tests slc)
include(GoogleTest)
gtest_discover_tests(compiler_tests DISCOVERY_TIMEOUT 60)

add_executable(runtime_tests
  runtime/rsl_math_test.cpp
  runtime/vm_test.cpp
  runtime/noise_test.cpp
  runtime/builtins_test.cpp
  runtime/footprint_test.cpp
  runtime/simd_test.cpp
  runtime/lane_loops_test.cpp
  runtime/profile_test.cpp)
target_link_libraries(runtime_tests PRIVATE mortar_compiler mortar_runtime GTest::gtest GTest::gtest_main)
target_compile_definitions(runtime_tests PRIVATE MORTAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(runtime_tests DISCOVERY_TIMEOUT 60)

# The language conformance suite: one folder per feature, each a shader and its expected result
# (tests/conformance/README.md). The driver lists the folders when it runs.
add_executable(conformance_tests conformance/conformance_test.cpp)
target_link_libraries(conformance_tests PRIVATE mortar_compiler mortar_runtime GTest::gtest GTest::gtest_main)
target_include_directories(conformance_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(conformance_tests PRIVATE MORTAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(conformance_tests DISCOVERY_TIMEOUT 60)

# The programs end to end, and the interrupt handling they share (tools/interrupt.h).
add_executable(tools_tests tools/tools_test.cpp tools/interrupt_test.cpp)
target_link_libraries(tools_tests PRIVATE mortar_tools GTest::gtest GTest::gtest_main)
target_include_directories(tools_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(tools_tests PRIVATE
  MORTAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MORTAR_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
add_dependencies(tools_tests slc slinfo slrun slrender)
# --help, --version, exit statuses and which stream gets what, for every program in tools/.
target_sources(tools_tests PRIVATE tools/cli_test.cpp)
# slrun --profile and slrender --profile against hand counts and --stats.
target_sources(tools_tests PRIVATE tools/profile_cli_test.cpp)
# slrender without OpenImageIO until a texture or a format needs its plugin.
target_sources(tools_tests PRIVATE tools/plugin_test.cpp tools/shadowmap_cli_test.cpp)
add_dependencies(tools_tests mortar_oiio)
add_dependencies(tools_tests builtin_coverage)
gtest_discover_tests(tools_tests DISCOVERY_TIMEOUT 60)

# slrender --serve over HTTP (a real server on a free port); reads the PNGs back with OpenImageIO.
add_executable(serve_tests tools/serve_test.cpp)
target_link_libraries(serve_tests PRIVATE OpenImageIO::OpenImageIO PkgConfig::HTTPLIB nlohmann_json::nlohmann_json
                      GTest::gtest GTest::gtest_main)
target_include_directories(serve_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(serve_tests PRIVATE MORTAR_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
add_dependencies(serve_tests slrender)
gtest_discover_tests(serve_tests DISCOVERY_TIMEOUT 60)

# slrender --watch with its shader rewritten underneath it; reads the PNGs back with OpenImageIO.
add_executable(watch_tests tools/watch_test.cpp)
target_link_libraries(watch_tests PRIVATE OpenImageIO::OpenImageIO GTest::gtest GTest::gtest_main)
target_include_directories(watch_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(watch_tests PRIVATE MORTAR_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
add_dependencies(watch_tests slrender)
gtest_discover_tests(watch_tests DISCOVERY_TIMEOUT 60)

add_executable(render_tests render/render_test.cpp render/textures_test.cpp render/simd_render_test.cpp)
target_sources(render_tests PRIVATE render/native_match_test.cpp render/footprint_render_test.cpp)
target_sources(render_tests PRIVATE render/classic_test.cpp render/displacement_test.cpp render/projection_test.cpp)
target_sources(render_tests PRIVATE render/stages_test.cpp render/shipped_test.cpp
  render/coverage_test.cpp)
target_sources(render_tests PRIVATE render/shadow_test.cpp render/pipeline_test.cpp render/bandlimit_render_test.cpp)
target_link_libraries(render_tests PRIVATE mortar_compiler mortar_render GTest::gtest GTest::gtest_main)
target_include_directories(render_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(render_tests PRIVATE MORTAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(render_tests DISCOVERY_TIMEOUT 60)

# Golden images, and the texture maps' tests (which write their maps with OpenImageIO).
add_executable(golden_tests render/golden_test.cpp)
target_link_libraries(golden_tests PRIVATE mortar_compiler mortar_image OpenImageIO::OpenImageIO GTest::gtest
                      GTest::gtest_main)
target_include_directories(golden_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(golden_tests PRIVATE MORTAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(golden_tests DISCOVERY_TIMEOUT 60)

# The image writers (PNG, OpenEXR, and the plugin's formats), read back with OpenImageIO.
find_package(OpenEXR 3 REQUIRED CONFIG)
add_executable(image_io_tests render/image_io_test.cpp render/fast_deflate_test.cpp)
find_package(ZLIB REQUIRED)  # the fast deflate's streams are checked with zlib's inflate
target_link_libraries(image_io_tests PRIVATE mortar_image OpenImageIO::OpenImageIO OpenEXR::OpenEXRCore ZLIB::ZLIB
                      PkgConfig::LIBDEFLATE GTest::gtest GTest::gtest_main)
target_include_directories(image_io_tests PRIVATE ${PROJECT_SOURCE_DIR})
gtest_discover_tests(image_io_tests DISCOVERY_TIMEOUT 60)

# The RI 3.2 coverage table in docs/language.md is what the compiler and VM take today, and >= 90%.
add_test(NAME BuiltinCoverage.TableIsCurrent COMMAND builtin_coverage --check ${PROJECT_SOURCE_DIR}/docs/language.md)
target_sources(render_tests PRIVATE render/nonfinite_test.cpp)

# The stability suite: each method driven to where it is known to break (docs/stability.md), and
# the program that prints that page's table (not a test).
add_executable(stability_tests
  stability/noise_stability_test.cpp
  stability/pole_test.cpp
  stability/grazing_test.cpp
  stability/arithmetic_edges_test.cpp)
target_link_libraries(stability_tests PRIVATE mortar_compiler mortar_render GTest::gtest GTest::gtest_main)
target_include_directories(stability_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(stability_tests PRIVATE MORTAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(stability_tests DISCOVERY_TIMEOUT 60)
add_executable(stability_report stability/stability_report.cpp)
target_link_libraries(stability_report PRIVATE mortar_compiler mortar_render)
target_include_directories(stability_report PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(stability_report PRIVATE MORTAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_sources(golden_tests PRIVATE render/texture_test.cpp render/skybox_test.cpp)
target_sources(golden_tests PRIVATE render/cubemap_test.cpp render/textureinfo_test.cpp)
target_sources(golden_tests PRIVATE render/shadow_map_file_test.cpp)

# The embedding API through its shared libraries, as a host links them (include/mortar/).
add_executable(api_tests api/api_test.cpp)
target_link_libraries(api_tests PRIVATE Mortar::mortar Mortar::mortar_image GTest::gtest GTest::gtest_main)
target_include_directories(api_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(api_tests PRIVATE MORTAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(api_tests DISCOVERY_TIMEOUT 60)

# cmake --install into a temporary prefix, then examples/embed built against it with find_package(Mortar).
add_test(NAME Install.ExampleBuildsAgainstTheInstalledPackage
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/install/install_test.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CXX_COMPILER} "$<$<BOOL:${MORTAR_SANITIZE}>:-fsanitize=address,undefined>")
set_tests_properties(Install.ExampleBuildsAgainstTheInstalledPackage PROPERTIES TIMEOUT 300)

# The conformance and stability suites once more, whole, on each SIMD target below the best
# (MORTAR_SIMD sets a process's default target; one the machine lacks falls back to the best).
foreach(simd_target scalar sse4 avx2)
  add_test(NAME conformance_on_${simd_target} COMMAND conformance_tests)
  add_test(NAME stability_on_${simd_target} COMMAND stability_tests)
  set_tests_properties(conformance_on_${simd_target} stability_on_${simd_target}
                       PROPERTIES ENVIRONMENT MORTAR_SIMD=${simd_target})
endforeach()
add_test(NAME simd_default_from_environment COMMAND runtime_tests --gtest_filter=Simd.TheDefaultTargetIsMortarSimdsOrTheBest)
set_tests_properties(simd_default_from_environment PROPERTIES ENVIRONMENT MORTAR_SIMD=sse4)
