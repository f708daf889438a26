// Internal to dice/src/output: the direct writers behind dice::write_image (image_file.h).
#pragma once

#include <string>

#include "dice/output/image_file.h"

namespace dice::detail {

bool write_tiff(const std::string& path, const ImageLayout& layout, PixelType type, const void* pixels,
                std::string& error);  // tiff_writer.cpp
bool write_png(const std::string& path, const ImageLayout& layout, PixelType type, const void* pixels,
               std::string& error);   // png_writer.cpp
bool write_exr(const std::string& path, const ImageLayout& layout, PixelType type, const void* pixels,
               std::string& error);   // exr_writer.cpp

// Whether libtiff / libpng (opened on first use, image_libs_lazy.cpp) can be loaded; false with
// the reason in `error`.
bool tiff_library(std::string& error);
bool png_library(std::string& error);

// Bytes per channel value of a pixel type.
inline size_t type_size(PixelType t) {
  switch (t) {
    case PixelType::u8: return 1;
    case PixelType::u16: return 2;
    case PixelType::u32:
    case PixelType::f32: return 4;
  }
  return 4;
}

}  // namespace dice::detail
