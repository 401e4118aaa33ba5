# The embedding API (include/mortar/): Mortar::mortar, a shared library over the compiler, the VM
# and the renderer, and Mortar::mortar_image, the one part that links OpenImageIO. Both export
# only the API's symbols; the static libraries inside them stay hidden. Also the install rules of
# the libraries, headers, shipped shaders and the CMake package (docs/embedding.md).
include(CMakePackageConfigHelpers)

# The static libraries that go into the shared ones must be position independent. Without
# semantic interposition GCC keeps inlining across their functions as it does for executables.
set(mortar_api_parts mortar_bytecode mortar_compiler mortar_runtime mortar_render mortar_image)
set_target_properties(${mortar_api_parts} PROPERTIES POSITION_INDEPENDENT_CODE ON)
foreach(part ${mortar_api_parts})
  target_compile_options(${part} PRIVATE -fno-semantic-interposition)
endforeach()

function(mortar_api_library target output_name)
  set_target_properties(${target} PROPERTIES
    OUTPUT_NAME ${output_name}
    EXPORT_NAME ${output_name}
    VERSION ${PROJECT_VERSION}
    SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    # The two libraries are installed side by side; mortar_image finds mortar beside itself.
    INSTALL_RPATH "$ORIGIN")
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(${target} PUBLIC cxx_std_17)
  # Symbols of the static parts stay inside; an undefined symbol is a link error here, not in a
  # host (except under the sanitizers, whose runtime the executable brings).
  target_link_options(${target} PRIVATE -Wl,--exclude-libs,ALL
                      $<$<NOT:$<OR:$<BOOL:${MORTAR_SANITIZE}>,$<BOOL:${MORTAR_FUZZ}>>>:-Wl,--no-undefined>)
endfunction()

# The shipped shaders are compiled into the library too (the tools' generated table).
add_library(mortar_api SHARED shading_system.cpp ${PROJECT_BINARY_DIR}/tools/embedded_shaders.cpp)
mortar_api_library(mortar_api mortar)
target_compile_definitions(mortar_api PRIVATE MORTAR_VERSION_STRING="${PROJECT_VERSION}")
target_link_libraries(mortar_api PRIVATE mortar_compiler mortar_render)
add_library(Mortar::mortar ALIAS mortar_api)

add_library(mortar_api_image SHARED image_output.cpp)
mortar_api_library(mortar_api_image mortar_image)
target_link_libraries(mortar_api_image PUBLIC mortar_api PRIVATE mortar_image)
add_library(Mortar::mortar_image ALIAS mortar_api_image)

set(MORTAR_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/Mortar)
set(MORTAR_SHADER_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/mortar/shaders)
install(TARGETS mortar_api mortar_api_image EXPORT MortarTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/mortar DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/shaders/ DESTINATION ${MORTAR_SHADER_INSTALL_DIR}
  FILES_MATCHING PATTERN "*.sl" PATTERN "*.h")
install(EXPORT MortarTargets NAMESPACE Mortar:: DESTINATION ${MORTAR_CMAKE_INSTALL_DIR})
configure_package_config_file(MortarConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/MortarConfig.cmake
  INSTALL_DESTINATION ${MORTAR_CMAKE_INSTALL_DIR}
  PATH_VARS MORTAR_SHADER_INSTALL_DIR)
# 0.x: a minor version may change the API, so only the same MAJOR.MINOR is compatible.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/MortarConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/MortarConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/MortarConfigVersion.cmake
  DESTINATION ${MORTAR_CMAKE_INSTALL_DIR})
