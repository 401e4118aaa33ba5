# The runtime: bytecode format, loader and verifier, the batched VM and the builtin library.
# The bytecode format alone, for the compiler and slinfo (no VM, no images).
add_library(mortar_bytecode STATIC bytecode.cpp)
target_include_directories(mortar_bytecode PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mortar_bytecode PUBLIC fmt::fmt)

add_library(mortar_runtime STATIC
  rsl_math.cpp
  noise.cpp
  vm.cpp
  kernels.cpp
  bandlimit_kernels.cpp
  grid.cpp
  camera_spaces.cpp
  profile.cpp
  simd.cpp
  simd_noise.cpp)
target_include_directories(mortar_runtime PUBLIC ${PROJECT_SOURCE_DIR})
# Highway's headers: the SIMD kernels, one source compiled for every target. runtime/simd.cpp
# chooses the target, so no program links Highway's library.
find_package(hwy REQUIRED)
target_include_directories(mortar_runtime PRIVATE $<TARGET_PROPERTY:hwy::hwy,INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(mortar_runtime PUBLIC mortar_bytecode glm::glm fmt::fmt)

# The renderer (no image files: those are image_io's).
add_library(mortar_render STATIC render/render.cpp render/stages.cpp render/scene.cpp render/shadow_map.cpp
  render/stages/view.cpp render/stages/lanes.cpp render/stages/film.cpp
  render/stages/coverage.cpp)
target_link_libraries(mortar_render PUBLIC mortar_runtime)
find_package(Threads REQUIRED)
target_link_libraries(mortar_render PUBLIC Threads::Threads)

# Image files: PNG and OpenEXR written directly through libpng and OpenEXR, whose few libraries
# load in milliseconds; everything that needs OpenImageIO (texture maps, other formats) is in the
# plugin below, which image_io opens with dlopen only when it is needed.
find_package(PNG REQUIRED)
# OpenEXR's core (C) library lays out the file; fast_deflate.cpp compresses its chunks (with
# libdeflate's Adler-32).
find_package(OpenEXR 3 REQUIRED CONFIG)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET GLOBAL libdeflate)
add_library(mortar_image STATIC render/image_io.cpp render/fast_deflate.cpp render/cube_map.cpp)
target_link_libraries(mortar_image PUBLIC mortar_render
                      PRIVATE PNG::PNG OpenEXR::OpenEXRCore PkgConfig::LIBDEFLATE ${CMAKE_DL_LIBS})
# Where the plugin is from the programs' folder, in the install (and in the build tree: bin/, lib/).
file(RELATIVE_PATH MORTAR_LIB_FROM_BIN /${CMAKE_INSTALL_BINDIR} /${CMAKE_INSTALL_LIBDIR})
target_compile_definitions(mortar_image PRIVATE MORTAR_LIB_FROM_BIN="${MORTAR_LIB_FROM_BIN}")

# libmortar_oiio.so, the OpenImageIO plugin (image_io_plugin.h): built with anything that links
# mortar_image, into lib/ of the build tree and of the install, where image_io looks for it.
add_library(mortar_oiio MODULE render/oiio_plugin.cpp render/cube_map.cpp)
set_target_properties(mortar_oiio PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(mortar_oiio PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(mortar_oiio PRIVATE OpenImageIO::OpenImageIO fmt::fmt glm::glm)
# An undefined symbol is a link error here rather than a dlopen failure in a render (except under
# the sanitizers, whose runtime the executable brings).
target_link_options(mortar_oiio PRIVATE
  $<$<NOT:$<OR:$<BOOL:${MORTAR_SANITIZE}>,$<BOOL:${MORTAR_FUZZ}>>>:-Wl,--no-undefined>)
add_dependencies(mortar_image mortar_oiio)
install(TARGETS mortar_oiio LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
