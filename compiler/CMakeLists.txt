# The front end: preprocessor, re2c lexer, bison parser, AST and checker.
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/lexer.cpp
  COMMAND ${RE2C_EXECUTABLE} --no-generation-date -W -Werror --no-debug-info -o ${CMAKE_CURRENT_BINARY_DIR}/lexer.cpp ${CMAKE_CURRENT_SOURCE_DIR}/lexer.re
  DEPENDS lexer.re token.h
  COMMENT "re2c lexer.re"
  VERBATIM)
bison_target(mortar_parser parser.y ${CMAKE_CURRENT_BINARY_DIR}/parser.cpp
  DEFINES_FILE ${CMAKE_CURRENT_BINARY_DIR}/parser.hpp
  COMPILE_FLAGS "-Wall -Werror")

add_library(mortar_compiler STATIC
  source.cpp
  diagnostics.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/lexer.cpp
  preprocess.cpp
  ${BISON_mortar_parser_OUTPUTS}
  parse.cpp
  types.cpp
  builtins.cpp
  typecheck.cpp
  codegen.cpp
  bandlimit.cpp
  frontend.cpp)
target_include_directories(mortar_compiler
  PUBLIC ${PROJECT_SOURCE_DIR}
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
# rsl_math.h (header-only use): constant folding calls the runtime's own scalar functions.
target_link_libraries(mortar_compiler PUBLIC mortar_bytecode glm::glm fmt::fmt)
