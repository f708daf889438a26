# slander: the SIMD grid shading VM (loader, engine, built-ins, debug interface).
# slander_tables: the .def tables only (opcodes.def, builtins.def, globals.def), for giles.
add_library(slander_tables INTERFACE)
target_include_directories(slander_tables INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)

include(${CMAKE_CURRENT_SOURCE_DIR}/src/lib/sources.cmake)  # the SL math library (src/lib/)

add_library(slander
  src/types.cpp
  src/grid.cpp
  src/loader.cpp
  src/disasm.cpp
  src/interp.cpp
  src/kernels_ops.cpp
  src/kernels_call.cpp
  src/builtins_math.cpp
  src/builtins_geom.cpp
  src/builtins_string.cpp
  src/builtins_texture.cpp
  src/builtins_ray.cpp
  src/lighting.cpp
  src/engine.cpp
  src/debug.cpp
  src/lookup_log.cpp
  src/pixel_space.cpp
  src/debug_faults.cpp
  src/shared_textures.cpp
  ${SLANDER_LIB_SOURCES}
)
target_include_directories(slander PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(slander PUBLIC Imath::Imath buffy_common PRIVATE buffy_warnings fmt::fmt buffy_oiio_loader Threads::Threads)
# The kernels are loops over a grid's points. GCC's -O2 vectorises only loops of known trip count
# (its "very-cheap" cost model); the VM's run over n points, so it gets the cost model of -O3.
# -fno-math-errno lets sqrt vectorise (nothing in the VM reads errno after a math function).
# Neither reorders floating point operations (no -ffast-math): results stay bit-identical.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(slander PRIVATE $<$<NOT:$<CONFIG:Debug>>:-ftree-vectorize -fvect-cost-model=dynamic -fno-math-errno>)
endif()

# slander_embed: the embeddable C/C++ API (include/slander/embed.h) for host programs; it
# compiles .sl sources with giles in-process.
if(TARGET giles)
  add_library(slander_embed STATIC src/embed/embed.cpp)
  target_link_libraries(slander_embed PUBLIC slander PRIVATE buffy_warnings giles)
endif()
