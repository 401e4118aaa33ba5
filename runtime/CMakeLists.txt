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
  grid.cpp
  simd.cpp
  simd_noise.cpp)
target_include_directories(mortar_runtime PUBLIC ${PROJECT_SOURCE_DIR})
# Highway's headers: the SIMD kernels, one source compiled for every target. runtime/simd.cpp
# chooses the target, so no program links Highway's library.
find_package(hwy REQUIRED)
target_include_directories(mortar_runtime PRIVATE $<TARGET_PROPERTY:hwy::hwy,INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(mortar_runtime PUBLIC mortar_bytecode glm::glm fmt::fmt)

# The renderer (no image files: those are image_io's).
add_library(mortar_render STATIC render/render.cpp)
target_link_libraries(mortar_render PUBLIC mortar_runtime)
find_package(Threads REQUIRED)
target_link_libraries(mortar_render PUBLIC Threads::Threads)

# Image output through OpenImageIO: the only code that links it.
add_library(mortar_image STATIC render/image_io.cpp render/cube_map.cpp)
target_link_libraries(mortar_image PUBLIC mortar_render OpenImageIO::OpenImageIO)
