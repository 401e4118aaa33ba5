# Two small hosts of Mortar's embedding API, built against an installed Mortar:
#   cmake -S examples/embed -B build-example -DCMAKE_PREFIX_PATH=/where/mortar/is/installed
# shade_points links Mortar::mortar only (no OpenImageIO); render_file adds Mortar::mortar_image.
cmake_minimum_required(VERSION 3.16)
project(mortar_embed_example LANGUAGES CXX)

find_package(Mortar 0.1 REQUIRED)

add_executable(shade_points shade_points.cpp)
target_link_libraries(shade_points PRIVATE Mortar::mortar)

add_executable(render_file render_file.cpp)
target_link_libraries(render_file PRIVATE Mortar::mortar_image)
target_compile_definitions(render_file PRIVATE MORTAR_SHADER_DIR="${MORTAR_SHADER_DIR}")
