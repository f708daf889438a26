# slander: the SIMD grid shading VM (loader, engine, built-ins, debug interface).
# slander_tables: the .def tables only (opcodes.def, builtins.def, globals.def), for giles.
add_library(slander_tables INTERFACE)
target_include_directories(slander_tables INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)

set(SLANDER_CORE_SOURCES)
foreach(src diagnostics.cpp types.cpp grid.cpp loader.cpp disasm.cpp)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/${src})
    list(APPEND SLANDER_CORE_SOURCES src/${src})
  endif()
endforeach()
if(SLANDER_CORE_SOURCES)
  add_library(slander ${SLANDER_CORE_SOURCES})
  target_include_directories(slander PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                             PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(slander PUBLIC Imath::Imath PRIVATE buffy_warnings fmt::fmt PkgConfig::OIIO)
endif()
