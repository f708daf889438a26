// The TIFF writer (libtiff): scanline strips, contiguous channels, written the way OpenImageIO
// writes and reads them back (dice/output/image_file.h): the first three channels RGB (fewer:
// grey), the alpha channel as associated alpha, other channels unspecified extra samples; the
// data window's origin in XPOSITION/YPOSITION (no resolution: pixels), the full size in Pixar's
// IMAGEFULLWIDTH/LENGTH tags, and the shadow matrices in Pixar's matrix tags.
#include <tiffio.h>

#include <algorithm>
#include <cstdarg>
#include <cstdio>
#include <vector>

#include "image_writers.h"

namespace dice::detail {

namespace {

int on_error(TIFF*, void* user, const char* module, const char* fmt, va_list ap) {
  auto* message = static_cast<std::string*>(user);
  char buf[512];
  std::vsnprintf(buf, sizeof buf, fmt, ap);
  if (message->empty()) *message = buf;
  return 1;
}

int on_warning(TIFF*, void*, const char*, const char*, va_list) { return 1; }  // quiet

}  // namespace

bool write_tiff(const std::string& path, const ImageLayout& l, PixelType type, const void* pixels,
                std::string& error) {
  if (!tiff_library(error)) return false;
  std::string message;
  TIFFOpenOptions* opts = TIFFOpenOptionsAlloc();
  TIFFOpenOptionsSetErrorHandlerExtR(opts, on_error, &message);
  TIFFOpenOptionsSetWarningHandlerExtR(opts, on_warning, nullptr);
  TIFF* tif = TIFFOpenExt(path.c_str(), "w", opts);
  TIFFOpenOptionsFree(opts);
  if (!tif) {
    error = message.empty() ? "cannot open the file for writing" : message;
    return false;
  }
  const int nch = l.channels;
  const size_t bytes = type_size(type);
  TIFFSetField(tif, TIFFTAG_IMAGEWIDTH, uint32_t(l.width));
  TIFFSetField(tif, TIFFTAG_IMAGELENGTH, uint32_t(l.height));
  TIFFSetField(tif, TIFFTAG_SAMPLESPERPIXEL, uint16_t(nch));
  TIFFSetField(tif, TIFFTAG_BITSPERSAMPLE, uint16_t(bytes * 8));
  TIFFSetField(tif, TIFFTAG_SAMPLEFORMAT, uint16_t(type == PixelType::f32 ? SAMPLEFORMAT_IEEEFP : SAMPLEFORMAT_UINT));
  TIFFSetField(tif, TIFFTAG_PLANARCONFIG, uint16_t(PLANARCONFIG_CONTIG));
  TIFFSetField(tif, TIFFTAG_ORIENTATION, uint16_t(ORIENTATION_TOPLEFT));
  const int colour = nch >= 3 ? 3 : 1;
  TIFFSetField(tif, TIFFTAG_PHOTOMETRIC, uint16_t(colour == 3 ? PHOTOMETRIC_RGB : PHOTOMETRIC_MINISBLACK));
  if (nch > colour) {
    std::vector<uint16_t> extra(size_t(nch - colour), uint16_t(EXTRASAMPLE_UNSPECIFIED));
    if (l.alpha_channel >= colour && l.alpha_channel < nch)
      extra[size_t(l.alpha_channel - colour)] = EXTRASAMPLE_ASSOCALPHA;
    TIFFSetField(tif, TIFFTAG_EXTRASAMPLES, uint16_t(extra.size()), extra.data());
  }
  if (l.compression != "none") {
    TIFFSetField(tif, TIFFTAG_COMPRESSION, uint16_t(COMPRESSION_ADOBE_DEFLATE));
    TIFFSetField(tif, TIFFTAG_PREDICTOR,
                 uint16_t(type == PixelType::f32 ? PREDICTOR_FLOATINGPOINT : PREDICTOR_HORIZONTAL));
  } else {
    TIFFSetField(tif, TIFFTAG_COMPRESSION, uint16_t(COMPRESSION_NONE));
  }
  const uint32_t rows = 32;
  TIFFSetField(tif, TIFFTAG_ROWSPERSTRIP, rows);
  // Positions are unsigned rationals: a negative origin cannot be stored (it reads back as 0).
  if ((l.x > 0 || l.y > 0) && l.x >= 0 && l.y >= 0) {
    TIFFSetField(tif, TIFFTAG_XPOSITION, float(l.x));
    TIFFSetField(tif, TIFFTAG_YPOSITION, float(l.y));
  }
  const int fw = l.full_width > 0 ? l.full_width : l.width, fh = l.full_height > 0 ? l.full_height : l.height;
  if (fw != l.width || fh != l.height) {
    TIFFSetField(tif, TIFFTAG_PIXAR_IMAGEFULLWIDTH, uint32_t(fw));
    TIFFSetField(tif, TIFFTAG_PIXAR_IMAGEFULLLENGTH, uint32_t(fh));
  }
  if (l.has_matrices) {
    TIFFSetField(tif, TIFFTAG_PIXAR_MATRIX_WORLDTOCAMERA, l.world_to_camera.data());
    TIFFSetField(tif, TIFFTAG_PIXAR_MATRIX_WORLDTOSCREEN, l.world_to_screen.data());
  }
  TIFFSetField(tif, TIFFTAG_SOFTWARE, "buffy");

  // One strip at a time (TIFFWriteEncodedStrip): libtiff compresses a whole strip with
  // libdeflate, several times faster than zlib's streaming on scanlines. Its predictors work in
  // place, so each strip is written from a copy.
  const size_t row_bytes = size_t(l.width) * size_t(nch) * bytes;
  std::vector<unsigned char> strip(row_bytes * rows);
  bool ok = true;
  for (uint32_t s = 0, y0 = 0; y0 < uint32_t(l.height) && ok; ++s, y0 += rows) {
    const size_t n = row_bytes * std::min<size_t>(rows, size_t(l.height) - y0);
    const auto* src = static_cast<const unsigned char*>(pixels) + size_t(y0) * row_bytes;
    std::copy(src, src + n, strip.begin());
    ok = TIFFWriteEncodedStrip(tif, s, strip.data(), tmsize_t(n)) >= 0;
  }
  if (ok) ok = TIFFFlush(tif) == 1;
  TIFFClose(tif);
  if (!ok) error = message.empty() ? "cannot write the pixels" : message;
  return ok;
}

}  // namespace dice::detail
