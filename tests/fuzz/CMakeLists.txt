# libFuzzer targets (configure with CXX=clang++ -DMORTAR_FUZZ=ON); see docs/architecture.md.
# Seed inputs are in corpus/<target>/, inputs that once crashed in regressions/<target>/, and
# tools/sanitize_and_fuzz.sh runs every target on both.
add_executable(frontend_fuzz frontend_fuzz.cpp)
target_link_libraries(frontend_fuzz PRIVATE mortar_compiler)
target_link_options(frontend_fuzz PRIVATE -fsanitize=fuzzer)

add_executable(slo_fuzz slo_fuzz.cpp)
target_link_libraries(slo_fuzz PRIVATE mortar_render)
target_link_options(slo_fuzz PRIVATE -fsanitize=fuzzer)

add_executable(param_fuzz param_fuzz.cpp)
target_link_libraries(param_fuzz PRIVATE mortar_tools mortar_runtime)
target_link_options(param_fuzz PRIVATE -fsanitize=fuzzer)

# slo_fuzz's seeds are compiled, not committed: corpus/slo_fuzz/*.sl and a few shipped shaders,
# through this tree's slc, into corpus/slo_fuzz/ under the build folder.
file(GLOB slo_seed_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/slo_fuzz/*.sl)
foreach(shader brick plastic spotlight wood_noise marble)
  list(APPEND slo_seed_sources ${PROJECT_SOURCE_DIR}/shaders/${shader}.sl)
endforeach()
set(slo_seeds "")
foreach(source ${slo_seed_sources})
  get_filename_component(name ${source} NAME_WE)
  set(seed ${CMAKE_CURRENT_BINARY_DIR}/corpus/slo_fuzz/${name}.slo)
  add_custom_command(OUTPUT ${seed}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/corpus/slo_fuzz
    COMMAND slc ${source} -o ${seed}
    DEPENDS slc ${source}
    VERBATIM)
  list(APPEND slo_seeds ${seed})
endforeach()
add_custom_target(slo_fuzz_seeds DEPENDS ${slo_seeds})
add_dependencies(slo_fuzz slo_fuzz_seeds)

# FastDeflate's streams against zlib's inflate; seeds in corpus/deflate_fuzz/.
find_package(ZLIB REQUIRED)
add_executable(deflate_fuzz deflate_fuzz.cpp)
target_link_libraries(deflate_fuzz PRIVATE mortar_image ZLIB::ZLIB)
target_include_directories(deflate_fuzz PRIVATE ${PROJECT_SOURCE_DIR})
target_link_options(deflate_fuzz PRIVATE -fsanitize=fuzzer)
