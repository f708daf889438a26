# The OpenImageIO plugin: executables do not link OpenImageIO, everyday work never loads it, and
# a plugin that cannot be loaded costs only the requests that need it, with the reason.
if(NOT TARGET buffy)
  return()
endif()
add_test(NAME OiioPlugin.ExecutablesDoNotLinkOpenImageIO
         COMMAND ${CMAKE_COMMAND} "-DEXES=$<TARGET_FILE:buffy>;$<TARGET_FILE:giles_cli>"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/no_oiio_linked.cmake)
# Likewise Embree, FFTW, GLFW/OpenGL, libtiff and libpng (buffy/lazy_library.h, docs/output.md).
add_test(NAME Startup.LazyLibrariesAreNotLinked
         COMMAND ${CMAKE_COMMAND} "-DEXES=$<TARGET_FILE:buffy>;$<TARGET_FILE:giles_cli>"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/no_lazy_linked.cmake)
set(_missing ${CMAKE_CURRENT_BINARY_DIR}/missing/libbuffy_oiio.so)
set(_run ${CMAKE_CURRENT_SOURCE_DIR}/run_expect.cmake)
set(_sphere ${PROJECT_SOURCE_DIR}/tests/bench/startup/sphere.rib)
set(_check ${PROJECT_SOURCE_DIR}/tests/suite/scenes/maps_texture/check.tif)
set(_out ${CMAKE_CURRENT_BINARY_DIR})
# A render without textures writes TIFF, PNG and EXR without the plugin (--strict: any error fails).
foreach(ext tif png exr)
  add_test(NAME OiioPlugin.RenderTo_${ext}_NeedsNoPlugin
           COMMAND ${CMAKE_COMMAND} -DPLUGIN=${_missing} -DRC=0 -DFILE=${_out}/sphere.${ext}
                   "-DCMD=$<TARGET_FILE:buffy>;render;--strict;${_sphere};-o;${_out}/sphere.${ext}" -P ${_run})
endforeach()
add_test(NAME OiioPlugin.CompareWithoutPluginSaysWhy
         COMMAND ${CMAKE_COMMAND} -DPLUGIN=${_missing} -DRC=2
                 "-DOUT=buffy compare: error: cannot find the OpenImageIO plugin libbuffy_oiio.so .looked in [^;]*missing/libbuffy_oiio.so"
                 "-DCMD=$<TARGET_FILE:buffy>;compare;${_check};${_check}" -P ${_run})
add_test(NAME OiioPlugin.MaketxWithoutPluginSaysWhy
         COMMAND ${CMAKE_COMMAND} -DPLUGIN=${_missing} -DRC=1 "-DOUT=check.tx.: cannot find the OpenImageIO plugin"
                 "-DCMD=$<TARGET_FILE:buffy>;maketx;${_check};-o;${_out}/check.tx" -P ${_run})
# A texture lookup reports the plugin once and reads 0; the frame is still written (exit 0).
add_test(NAME OiioPlugin.TextureWithoutPluginSaysWhyAndRenders
         COMMAND ${CMAKE_COMMAND} -DPLUGIN=${_missing} -DRC=0 -DFILE=${_out}/texture_noplugin.tif
                 "-DOUT=texture: cannot read map .check.tif.: cannot find the OpenImageIO plugin"
                 "-DCMD=$<TARGET_FILE:buffy>;render;${CMAKE_CURRENT_SOURCE_DIR}/texture_noplugin.rib;-o;${_out}/texture_noplugin.tif"
                 -P ${_run}
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/tests/suite/scenes/maps_texture)
