# dice: the REYES renderer.
#   dice_scene  the scene side that needs no shading VM: camera, grids, primitives and their
#               bound/split/dice, SceneBuilder (RiTarget). Unit-testable on its own.
#   dice        everything: dice_scene + shading orchestration (slander), the bucket renderer,
#               the shader library, and the output side (hider, filters, framebuffer, displays:
#               dice/src/output/sources.cmake defines `dice_output`, linked here).
set(DICE_SCENE_SOURCES
  src/camera.cpp
  src/grid.cpp
  src/surface.cpp
  src/stitch.cpp
  src/quadrics.cpp
  src/patches.cpp
  src/polygons.cpp
  src/nupatch.cpp
  src/trim.cpp
  src/subdiv.cpp
  src/item_group.cpp
  src/points.cpp
  src/curves.cpp
  src/blobby_field.cpp
  src/blobby.cpp
  src/procedural.cpp
  src/ri_api.cpp
  src/primvars.cpp
  src/scene_builder.cpp
)
set(DICE_RENDER_SOURCES
  src/shading.cpp
  src/shader_search.cpp
  src/renderer.cpp
  src/object_shading.cpp
  src/frame.cpp
  src/tile.cpp
  src/tile_file.cpp
  src/raytrace/footprint.cpp
  src/raytrace/area_light.cpp
  src/raytrace/ray_scene.cpp
  src/raytrace/ray_services.cpp
)

include(${CMAKE_CURRENT_SOURCE_DIR}/src/output/sources.cmake)  # defines dice_output

add_library(dice_scene STATIC ${DICE_SCENE_SOURCES})
target_include_directories(dice_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(dice_scene PUBLIC ribparse Imath::Imath PRIVATE buffy_warnings fmt::fmt)
# SubdivisionMesh (src/subdiv.cpp only; no OpenSubdiv type in a public header).
target_link_libraries(dice_scene PRIVATE buffy_opensubdiv)
# Scene options carry the hider options and display requests.
target_link_libraries(dice_scene PUBLIC dice_output)
# Blobby repellers read depth maps through the OpenImageIO plugin (src/blobby_field.cpp).
target_link_libraries(dice_scene PRIVATE buffy_oiio_loader)
# Procedural "DynamicLoad": plug-ins are dlopen'ed and call the Ri* functions of include/ri.h,
# which every executable linking dice exports (only those: src/ri_exports.list).
target_link_libraries(dice_scene PRIVATE ${CMAKE_DL_LIBS})
target_link_options(dice_scene INTERFACE
                    "LINKER:--dynamic-list=${CMAKE_CURRENT_SOURCE_DIR}/src/ri_exports.list")

add_library(dice ${DICE_RENDER_SOURCES})
target_include_directories(dice PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# giles: shaders found as .sl are compiled in-process.
target_link_libraries(dice PUBLIC dice_scene dice_output slander
                      PRIVATE buffy_warnings fmt::fmt TBB::tbb giles)
# The tile files (src/tile_file.cpp) are read and written through OpenEXR directly.
target_link_libraries(dice PRIVATE PkgConfig::OPENEXR)
# Ray tracing for SL's trace/occlusion/transmission/gather (src/raytrace/; no Embree type in a
# public header). Embree is opened on the first ray (src/raytrace/embree_lazy.cpp), not linked:
# only its headers are used here.
target_sources(dice PRIVATE src/raytrace/embree_lazy.cpp)
target_include_directories(dice SYSTEM PRIVATE $<TARGET_PROPERTY:embree,INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(dice PRIVATE buffy_common)
