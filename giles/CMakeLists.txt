# giles: the Shading Language compiler (library `giles`, executable `giles`).
add_library(giles STATIC
  src/builtins.cpp
  src/compiler.cpp
  src/diagnostic.cpp
  src/lexer.cpp
  src/lower.cpp
  src/lower_call.cpp
  src/lower_expr.cpp
  src/lower_stmt.cpp
  src/lower_symbols.cpp
  src/parser.cpp
  src/preprocessor.cpp
  src/shader_info.cpp
  src/op_table.cpp
  src/slc_writer.cpp
  src/source.cpp
  src/storage.cpp)
target_include_directories(giles PUBLIC include PRIVATE src)
# giles reads .slc (shader info, the debugger's conditions and watches) only through slander's
# loader, so the library links the VM library (giles -> slander; slander never needs giles:
# slander_embed, which compiles with giles, is its own library).
target_link_libraries(giles PUBLIC buffy_common PRIVATE buffy_warnings slander)
# The standard headers (noises.h, ...): found next to the executable when installed, else here.
target_compile_definitions(giles PRIVATE
  BUFFY_SHADER_INCLUDE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../scenes/shaders/include")
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/../scenes/shaders/include/ DESTINATION share/buffy/shaders/include)

add_executable(giles_cli tools/giles_main.cpp)
set_target_properties(giles_cli PROPERTIES OUTPUT_NAME giles)
target_link_libraries(giles_cli PRIVATE giles slander buffy_warnings CLI11::CLI11)
