# Benchmarks (Google Benchmark).
add_executable(bench_frontend frontend_bench.cpp)
target_link_libraries(bench_frontend PRIVATE mortar_compiler benchmark::benchmark)
target_compile_definitions(bench_frontend PRIVATE MORTAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(bench_vm vm_bench.cpp)
target_link_libraries(bench_vm PRIVATE mortar_compiler mortar_runtime benchmark::benchmark)
target_include_directories(bench_vm PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(bench_vm PRIVATE MORTAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(bench_render render_bench.cpp)
target_link_libraries(bench_render PRIVATE mortar_compiler mortar_render)
target_include_directories(bench_render PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(bench_render PRIVATE MORTAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# One live-preview update: render and PNG encode (tools/serve.cpp's work per edit).
add_executable(bench_preview preview_bench.cpp)
target_link_libraries(bench_preview PRIVATE mortar_compiler mortar_render mortar_image benchmark::benchmark)
target_include_directories(bench_preview PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(bench_preview PRIVATE MORTAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The noise variants measured against the lecture's properties (docs/noise.md).
add_executable(noise_quality noise_quality.cpp)
target_link_libraries(noise_quality PRIVATE mortar_compiler mortar_image)
target_include_directories(noise_quality PRIVATE ${PROJECT_SOURCE_DIR})

# The speed-versus-accuracy study (docs/study.md). bench/study/run.sh runs all of it and draws the
# charts; its smoke mode (one shader, 32x32, no charts) is a test, so the study does not rot.
add_executable(bench_study study/study.cpp)
target_link_libraries(bench_study PRIVATE mortar_compiler mortar_image)
target_include_directories(bench_study PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(bench_study PRIVATE MORTAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME study_smoke
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/study/run.sh --smoke --study $<TARGET_FILE:bench_study>
                 --out ${CMAKE_CURRENT_BINARY_DIR}/study_smoke)

# --bandlimit against supersampling, shader by shader (issue 19's figures, docs/study.md).
add_executable(bench_bandlimit bandlimit_bench.cpp)
target_link_libraries(bench_bandlimit PRIVATE mortar_compiler mortar_image)
target_include_directories(bench_bandlimit PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(bench_bandlimit PRIVATE MORTAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The SIMD kernels alone, per point and target (runtime/simd_*.cpp).
add_executable(bench_simd simd_bench.cpp)
target_link_libraries(bench_simd PRIVATE mortar_runtime benchmark::benchmark)
target_include_directories(bench_simd PRIVATE ${PROJECT_SOURCE_DIR})

# The accuracy of the library's own sin and cos against long double (docs/architecture.md's table).
add_executable(math_accuracy math_accuracy.cpp)
target_link_libraries(math_accuracy PRIVATE glm::glm)
target_include_directories(math_accuracy PRIVATE ${PROJECT_SOURCE_DIR})
