# dice: the REYES renderer. Scene side (this file's sources): SceneBuilder, camera, primitives,
# split/dice, shading orchestration, the bucket driver. Output side (hider, filters,
# framebuffer, displays): dice/src/output/sources.cmake, which defines the `dice_output` library
# that `dice` links (so its sources compile once).
set(DICE_SOURCES
  src/camera.cpp
  src/grid.cpp
  src/surface.cpp
  src/quadrics.cpp
  src/patches.cpp
  src/polygons.cpp
  src/primvars.cpp
  src/scene_builder.cpp
)
foreach(src renderer.cpp shading.cpp shader_search.cpp)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/${src})
    list(APPEND DICE_SOURCES src/${src})
  endif()
endforeach()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/output/sources.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/src/output/sources.cmake)
endif()

add_library(dice ${DICE_SOURCES})
target_include_directories(dice PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(dice PUBLIC ribparse Imath::Imath PRIVATE buffy_warnings fmt::fmt TBB::tbb)
if(TARGET dice_output)
  target_link_libraries(dice PUBLIC dice_output)
endif()
if(TARGET slander)
  target_link_libraries(dice PUBLIC slander)
endif()
if(TARGET giles_lib)
  target_link_libraries(dice PRIVATE giles_lib)
  target_compile_definitions(dice PRIVATE DICE_HAVE_GILES=1)
endif()
