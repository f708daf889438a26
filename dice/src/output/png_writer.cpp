// The PNG writer (libpng): 1-4 channels as grey, grey + alpha, RGB, RGBA; uint8 or uint16.
// Like OpenImageIO (which reads the files back), float and uint32 values are written as uint8
// (floats clamped to [0,1]) and an alpha channel is stored unassociated (colour divided by
// alpha), as PNG defines it.
#include <png.h>

#include <algorithm>
#include <cmath>
#include <cerrno>
#include <csetjmp>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <vector>

#include "image_writers.h"

namespace dice::detail {

namespace {

struct PngMessage {
  std::string text;
};

void on_error(png_structp png, png_const_charp msg) {
  auto* m = static_cast<PngMessage*>(png_get_error_ptr(png));
  if (m && m->text.empty()) m->text = msg;
  png_longjmp(png, 1);
}

void on_warning(png_structp, png_const_charp) {}

template <typename T>
void unassociate(T* px, size_t n, int nch, int alpha) {
  const unsigned max = std::numeric_limits<T>::max();
  for (size_t i = 0; i < n; ++i, px += nch) {
    const unsigned a = px[alpha];
    if (a == 0) continue;
    for (int c = 0; c < nch; ++c)
      if (c != alpha) px[c] = T(std::min<unsigned long long>(max, (unsigned long long)px[c] * max / a));
  }
}

}  // namespace

bool write_png(const std::string& path, const ImageLayout& l, PixelType type, const void* pixels,
               std::string& error) {
  if (!png_library(error)) return false;
  const int nch = l.channels;
  if (nch < 1 || nch > 4) {
    error = "png holds 1 to 4 channels, not " + std::to_string(nch);
    return false;
  }
  // The stored values: uint8 or uint16, converted like OpenImageIO converts.
  const size_t n = size_t(l.width) * size_t(l.height);
  const bool wide = type == PixelType::u16;
  std::vector<png_byte> data(n * size_t(nch) * (wide ? 2 : 1));
  if (type == PixelType::u8) {
    std::copy_n(static_cast<const std::uint8_t*>(pixels), data.size(), data.begin());
  } else if (wide) {
    std::copy_n(static_cast<const unsigned char*>(pixels), data.size(), data.begin());
  } else {
    for (size_t i = 0; i < n * size_t(nch); ++i) {
      float v;
      if (type == PixelType::f32) {
        v = static_cast<const float*>(pixels)[i];
        if (!(v > 0.0f)) v = 0.0f;  // NaN too
      } else {
        v = float(static_cast<const std::uint32_t*>(pixels)[i]) / 4294967295.0f;
      }
      data[i] = png_byte(std::lround(std::min(v, 1.0f) * 255.0f));
    }
  }
  const int alpha = (nch == 2 || nch == 4) && l.alpha_channel == nch - 1 ? nch - 1 : -1;
  if (alpha >= 0) {
    if (wide)
      unassociate(reinterpret_cast<std::uint16_t*>(data.data()), n, nch, alpha);
    else
      unassociate(data.data(), n, nch, alpha);
  }

  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) {
    error = std::string("cannot open the file for writing: ") + std::strerror(errno);
    return false;
  }
  PngMessage message;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &message, on_error, on_warning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_write_struct(&png, nullptr);
    std::fclose(f);
    error = "out of memory";
    return false;
  }
  std::vector<png_bytep> rows(size_t(l.height));
  const size_t row_bytes = size_t(l.width) * size_t(nch) * (wide ? 2 : 1);
  for (int y = 0; y < l.height; ++y) rows[size_t(y)] = data.data() + size_t(y) * row_bytes;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(f);
    error = message.text.empty() ? "libpng failed" : message.text;
    return false;
  }
  png_init_io(png, f);
  static const int kColour[] = {PNG_COLOR_TYPE_GRAY, PNG_COLOR_TYPE_GRAY_ALPHA, PNG_COLOR_TYPE_RGB,
                                PNG_COLOR_TYPE_RGB_ALPHA};
  png_set_IHDR(png, info, png_uint_32(l.width), png_uint_32(l.height), wide ? 16 : 8, kColour[nch - 1],
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, 6);
  png_text text{};
  text.compression = PNG_TEXT_COMPRESSION_NONE;
  text.key = const_cast<png_charp>("Software");
  text.text = const_cast<png_charp>("buffy");
  png_set_text(png, info, &text, 1);
  png_write_info(png, info);
  if (wide) png_set_swap(png);  // PNG is big-endian
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  if (std::fclose(f) != 0) {
    error = "cannot finish the file";
    return false;
  }
  return true;
}

}  // namespace dice::detail
