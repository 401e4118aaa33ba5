# The command-line programs: thin mains over the libraries. None links OpenImageIO: slrender opens
# its plugin (runtime/render/image_io_plugin.h) when a texture or an image format needs it.
file(GLOB MORTAR_SHIPPED_SHADERS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/shaders/*.sl)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${MORTAR_SHIPPED_SHADERS})
set(MORTAR_EMBEDDED_SHADERS "")
foreach(shader ${MORTAR_SHIPPED_SHADERS})
  get_filename_component(name ${shader} NAME_WE)
  file(READ ${shader} text)
  string(APPEND MORTAR_EMBEDDED_SHADERS "    {\"${name}\", R\"mortar_sl(${text})mortar_sl\"},\n")
endforeach()
configure_file(embedded_shaders.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp @ONLY)

add_library(mortar_tools STATIC tool_util.cpp interrupt.cpp watch.cpp ${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp)
find_package(Threads REQUIRED)
target_link_libraries(mortar_tools PUBLIC mortar_compiler mortar_bytecode Threads::Threads)

add_executable(slc slc.cpp)
target_link_libraries(slc PRIVATE mortar_tools CLI11::CLI11)

add_executable(slinfo slinfo.cpp)
target_link_libraries(slinfo PRIVATE mortar_tools mortar_runtime CLI11::CLI11)

add_executable(slrun slrun.cpp)
target_link_libraries(slrun PRIVATE mortar_tools mortar_runtime CLI11::CLI11)

add_executable(slrender slrender.cpp)
target_link_libraries(slrender PRIVATE mortar_tools mortar_image CLI11::CLI11)

# slrender --serve, the live preview (serve.cpp), with its page (serve/) compiled in as byte arrays.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)
find_package(nlohmann_json 3 REQUIRED GLOBAL)
file(GLOB_RECURSE MORTAR_SERVE_ASSETS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/serve/*)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/serve_assets.cpp
  COMMAND ${CMAKE_COMMAND} -DASSET_DIR=${CMAKE_CURRENT_SOURCE_DIR}/serve
          -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/serve_assets.cpp -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  DEPENDS ${MORTAR_SERVE_ASSETS} ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  COMMENT "Embedding the preview page (tools/serve/)")
add_library(mortar_serve STATIC serve.cpp ${CMAKE_CURRENT_BINARY_DIR}/serve_assets.cpp)
target_link_libraries(mortar_serve PUBLIC mortar_tools mortar_image PRIVATE nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
file(RELATIVE_PATH MORTAR_LIB_FROM_BIN /${CMAKE_INSTALL_BINDIR} /${CMAKE_INSTALL_LIBDIR})
target_compile_definitions(mortar_serve PRIVATE MORTAR_LIB_FROM_BIN="${MORTAR_LIB_FROM_BIN}")
target_link_libraries(slrender PRIVATE mortar_serve)
# libmortar_http.so (http_plugin.h): cpp-httplib, with the OpenSSL and brotli Debian builds it
# with, opened by the preview alone, so that no other run of slrender loads or initialises them.
add_library(mortar_http MODULE http_plugin.cpp)
set_target_properties(mortar_http PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(mortar_http PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(mortar_http PRIVATE PkgConfig::HTTPLIB)
target_link_options(mortar_http PRIVATE
  $<$<NOT:$<OR:$<BOOL:${MORTAR_SANITIZE}>,$<BOOL:${MORTAR_FUZZ}>>>:-Wl,--no-undefined>)
add_dependencies(slrender mortar_http)
install(TARGETS mortar_http LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})

install(TARGETS slc slinfo slrun slrender RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The RI 3.2 builtin coverage table of docs/language.md (a development tool, not installed).
add_executable(builtin_coverage builtin_coverage.cpp)
target_link_libraries(builtin_coverage PRIVATE mortar_compiler mortar_runtime)
