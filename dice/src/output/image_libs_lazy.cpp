// libtiff and libpng, opened by the first TIFF or PNG display written (buffy/lazy_library.h):
// dice does not link them, so `buffy` processes that write no such image do not load them and
// the codec libraries under libtiff (JPEG, WebP, ZSTD, LZMA, LERC, JBIG, libdeflate). These are
// the functions tiff_writer.cpp and png_writer.cpp call, each forwarding to the real one (the
// signatures are checked against <tiffio.h> and <png.h> by the compiler). The writers first
// ask tiff_library() / png_library(), so a missing library fails the display with the reason.
#include <png.h>
#include <tiffio.h>

#include <cstdarg>
#include <cstdlib>
#include <string>

#include "buffy/lazy_library.h"
#include "image_writers.h"

#define BUFFY_STR2(x) #x
#define BUFFY_STR(x) BUFFY_STR2(x)

namespace {

buffy::LazyLibrary& libtiff() {
  static buffy::LazyLibrary lib("libtiff", {"libtiff.so.6"});
  return lib;
}

buffy::LazyLibrary& libpng() {
  static buffy::LazyLibrary lib(
      "libpng", {"libpng" BUFFY_STR(PNG_LIBPNG_VER_SONUM) ".so." BUFFY_STR(PNG_LIBPNG_VER_SONUM)});
  return lib;
}

}  // namespace

namespace dice::detail {

bool tiff_library(std::string& error) { return libtiff().load(&error); }
bool png_library(std::string& error) { return libpng().load(&error); }

}  // namespace dice::detail

#define BUFFY_TIFF(ret, name, params, args) BUFFY_LAZY_FORWARD(libtiff(), ret, name, params, args)
#define BUFFY_PNG(ret, name, params, args) BUFFY_LAZY_FORWARD(libpng(), ret, name, params, args)

BUFFY_TIFF(TIFFOpenOptions*, TIFFOpenOptionsAlloc, (void), ())
BUFFY_TIFF(void, TIFFOpenOptionsFree, (TIFFOpenOptions * opts), (opts))
BUFFY_TIFF(void, TIFFOpenOptionsSetErrorHandlerExtR,
           (TIFFOpenOptions * opts, TIFFErrorHandlerExtR handler, void* errorhandler_user_data),
           (opts, handler, errorhandler_user_data))
BUFFY_TIFF(void, TIFFOpenOptionsSetWarningHandlerExtR,
           (TIFFOpenOptions * opts, TIFFErrorHandlerExtR handler, void* warnhandler_user_data),
           (opts, handler, warnhandler_user_data))
BUFFY_TIFF(TIFF*, TIFFOpenExt, (const char* name, const char* mode, TIFFOpenOptions* opts), (name, mode, opts))
BUFFY_TIFF(int, TIFFVSetField, (TIFF * tif, uint32_t tag, va_list ap), (tif, tag, ap))
BUFFY_TIFF(tmsize_t, TIFFWriteEncodedStrip, (TIFF * tif, uint32_t strip, void* data, tmsize_t cc),
           (tif, strip, data, cc))
BUFFY_TIFF(int, TIFFFlush, (TIFF * tif), (tif))
BUFFY_TIFF(void, TIFFClose, (TIFF * tif), (tif))

// Variadic: through TIFFVSetField, as libtiff's own TIFFSetField does.
int TIFFSetField(TIFF* tif, uint32_t tag, ...) {
  va_list ap;
  va_start(ap, tag);
  const int ok = TIFFVSetField(tif, tag, ap);
  va_end(ap);
  return ok;
}

BUFFY_PNG(png_structp, png_create_write_struct,
          (png_const_charp user_png_ver, png_voidp error_ptr, png_error_ptr error_fn, png_error_ptr warn_fn),
          (user_png_ver, error_ptr, error_fn, warn_fn))
BUFFY_PNG(png_infop, png_create_info_struct, (png_const_structrp png_ptr), (png_ptr))
BUFFY_PNG(void, png_destroy_write_struct, (png_structpp png_ptr_ptr, png_infopp info_ptr_ptr),
          (png_ptr_ptr, info_ptr_ptr))
BUFFY_PNG(png_voidp, png_get_error_ptr, (png_const_structrp png_ptr), (png_ptr))
BUFFY_PNG(jmp_buf*, png_set_longjmp_fn, (png_structrp png_ptr, png_longjmp_ptr longjmp_fn, size_t jmp_buf_size),
          (png_ptr, longjmp_fn, jmp_buf_size))
BUFFY_PNG(void, png_init_io, (png_structrp png_ptr, png_FILE_p fp), (png_ptr, fp))
BUFFY_PNG(void, png_set_IHDR,
          (png_const_structrp png_ptr, png_inforp info_ptr, png_uint_32 width, png_uint_32 height, int bit_depth,
           int color_type, int interlace_method, int compression_method, int filter_method),
          (png_ptr, info_ptr, width, height, bit_depth, color_type, interlace_method, compression_method,
           filter_method))
BUFFY_PNG(void, png_set_compression_level, (png_structrp png_ptr, int level), (png_ptr, level))
BUFFY_PNG(void, png_set_text, (png_const_structrp png_ptr, png_inforp info_ptr, png_const_textp text_ptr, int num_text),
          (png_ptr, info_ptr, text_ptr, num_text))
BUFFY_PNG(void, png_write_info, (png_structrp png_ptr, png_const_inforp info_ptr), (png_ptr, info_ptr))
BUFFY_PNG(void, png_set_swap, (png_structrp png_ptr), (png_ptr))
BUFFY_PNG(void, png_write_image, (png_structrp png_ptr, png_bytepp image), (png_ptr, image))
BUFFY_PNG(void, png_write_end, (png_structrp png_ptr, png_inforp info_ptr), (png_ptr, info_ptr))

// Called only from libpng's error callbacks, so with libpng loaded; never returns.
void png_longjmp(png_const_structrp png_ptr, int val) {
  static const auto fn = reinterpret_cast<decltype(&::png_longjmp)>(libpng().symbol("png_longjmp"));
  if (fn) fn(png_ptr, val);
  std::abort();
}
