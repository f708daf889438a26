// The plugin's image comparison (ImageBufAlgo::compare) and difference image: |A - B| scaled
// so the largest difference is white (or by an explicit scale); with an alpha channel, each
// colour channel shows max(|dC|, |dA|) and the diff has no alpha, so coverage changes show.
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>

#include "plugin_impl.h"

namespace buffy_oiio {

namespace {

bool write_diff(const OIIO::ImageBuf& a, const OIIO::ImageBuf& b, double max_error,
                const CompareJob& job, std::string& error) {
  OIIO::ImageBuf diff = OIIO::ImageBufAlgo::absdiff(a, b);
  if (diff.has_error()) {
    error = "difference image: " + diff.geterror();
    return false;
  }
  float scale = job.diff_scale;
  if (!(scale > 0.0f)) {
    scale = max_error > 0 ? float(1.0 / max_error) : 1.0f;
    scale = std::min(scale, 1000.0f);
  }
  const OIIO::ImageSpec& spec = diff.spec();
  const int nc = spec.nchannels;
  const int alpha = spec.alpha_channel >= 0 ? spec.alpha_channel : (nc == 4 ? 3 : -1);
  const int out_nc = (alpha >= 0 && nc == 4) ? 3 : nc;
  OIIO::ImageSpec out_spec(spec.width, spec.height, out_nc, OIIO::TypeDesc::FLOAT);
  out_spec.x = spec.x;
  out_spec.y = spec.y;
  OIIO::ImageBuf out(out_spec);
  std::vector<float> px(static_cast<size_t>(nc)), o(static_cast<size_t>(out_nc));
  for (int y = spec.y; y < spec.y + spec.height; ++y)
    for (int x = spec.x; x < spec.x + spec.width; ++x) {
      diff.getpixel(x, y, px.data(), nc);
      for (int c = 0; c < out_nc; ++c) {
        float v = px[size_t(c)];
        if (out_nc != nc) v = std::max(v, px[size_t(alpha)]);
        if (!std::isfinite(v)) v = 1.0f / scale;
        o[size_t(c)] = std::min(1.0f, v * scale);
      }
      out.setpixel(x, y, o.data(), out_nc);
    }
  // 8-bit output when the format can hold it (png, tiff); float for exr.
  const std::string& f = job.diff_file;
  const bool exr = f.size() >= 4 && f.compare(f.size() - 4, 4, ".exr") == 0;
  out.set_write_format(exr ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8);
  if (!out.write(f)) {
    error = f + ": " + out.geterror();
    return false;
  }
  return true;
}

}  // namespace

bool oiio_compare(const CompareJob& job, CompareStats& r, std::string& error) {
  OIIO::ImageBuf a, b;
  if (!read_float_image(job.a, a, error) || !read_float_image(job.b, b, error)) return false;
  const OIIO::ImageSpec& sa = a.spec();
  const OIIO::ImageSpec& sb = b.spec();
  if (sa.width != sb.width || sa.height != sb.height) {
    error = "images differ in size: " + job.a + " is " + std::to_string(sa.width) + "x" +
            std::to_string(sa.height) + ", " + job.b + " is " + std::to_string(sb.width) + "x" +
            std::to_string(sb.height);
    return false;
  }
  if (sa.nchannels != sb.nchannels) {
    error = "images differ in channels: " + job.a + " has " + std::to_string(sa.nchannels) + ", " +
            job.b + " has " + std::to_string(sb.nchannels);
    return false;
  }
  // Compare pixel for pixel even when the data windows' origins differ.
  if (sa.x != sb.x || sa.y != sb.y) b.set_origin(sa.x, sa.y);
  const OIIO::ImageBufAlgo::CompareResults cr =
      OIIO::ImageBufAlgo::compare(a, b, job.failthresh, job.warnthresh);
  // CompareResults::error is also set merely because pixels failed (OIIO 2.4), so a real
  // failure is recognised by the buffers' own error state.
  if (cr.error && (a.has_error() || b.has_error())) {
    error = "comparison failed: " + a.geterror() + b.geterror();
    return false;
  }
  r.width = sa.width;
  r.height = sa.height;
  r.channels = sa.nchannels;
  r.psnr = cr.PSNR;
  r.max_error = cr.maxerror;
  r.max_x = cr.maxx;
  r.max_y = cr.maxy;
  r.max_c = cr.maxc;
  r.mean_error = cr.meanerror;
  r.rms_error = cr.rms_error;
  r.fail_pixels = (long long)cr.nfail;
  r.warn_pixels = (long long)cr.nwarn;
  if (!job.diff_file.empty()) r.diff_written = write_diff(a, b, cr.maxerror, job, r.diff_error);
  return true;
}

}  // namespace buffy_oiio
