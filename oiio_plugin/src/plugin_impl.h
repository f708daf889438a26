// Internal to the plugin: the pieces plugin.cpp puts together.
#pragma once

#include <memory>
#include <string>

#include <OpenImageIO/imagebuf.h>

#include "buffy_oiio/plugin.h"

namespace buffy_oiio {

std::unique_ptr<Textures> make_oiio_textures();                                  // textures.cpp
bool oiio_known_filter(const std::string& name);                                 // maps.cpp
bool oiio_make_map(const MapJob& job, std::string& error);                       // maps.cpp
bool oiio_compare(const CompareJob& job, CompareStats& stats, std::string& error);  // compare.cpp
bool oiio_write_image(const WriteJob& job, std::string& error);                  // images.cpp
bool oiio_read_image(const std::string& path, ReadImage& image, std::string& error);  // images.cpp
// The whole image as float pixels in `buf`; false and "path: why" in `error` if it cannot be read.
bool read_float_image(const std::string& path, OIIO::ImageBuf& buf, std::string& error);  // images.cpp

}  // namespace buffy_oiio
