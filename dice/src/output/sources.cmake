# dice/output: the hider, pixel filters, framebuffer, displays and image comparison.
# Sets DICE_OUTPUT_SOURCES (relative to dice/) for the `dice` library, and defines a standalone
# static library `dice_output` from the same sources, so the output side and its tests build
# even while the rest of dice is under construction. Include it from anywhere.
set(DICE_OUTPUT_SOURCES
  src/output/csg.cpp
  src/output/display.cpp
  src/output/display_write.cpp
  src/output/exr_writer.cpp
  src/output/framebuffer.cpp
  src/output/hider_options.cpp
  src/output/image_file.cpp
  src/output/image_libs_lazy.cpp
  src/output/image_compare.cpp
  src/output/make_maps.cpp
  src/output/pixel_filter.cpp
  src/output/png_writer.cpp
  src/output/resolve.cpp
  src/output/sample_blur.cpp
  src/output/sample_buffer.cpp
  src/output/tiff_writer.cpp
)
if(NOT TARGET dice_output)
  get_filename_component(_dice_output_root "${CMAKE_CURRENT_LIST_DIR}/../.." ABSOLUTE)
  set(_dice_output_files)
  foreach(src ${DICE_OUTPUT_SOURCES})
    list(APPEND _dice_output_files "${_dice_output_root}/${src}")
  endforeach()
  add_library(dice_output STATIC ${_dice_output_files})
  target_include_directories(dice_output PUBLIC "${_dice_output_root}/include")
  # OpenImageIO only through the plugin; TIFF, PNG and OpenEXR directly.
  # libtiff and libpng opened on first use (src/output/image_libs_lazy.cpp): their headers only.
  target_link_libraries(dice_output PRIVATE buffy_warnings buffy_oiio_loader buffy_common PkgConfig::OPENEXR)
  target_include_directories(dice_output SYSTEM PRIVATE ${TIFF_INCLUDE_DIRS} ${PNG_INCLUDE_DIRS})
endif()
