// Image comparison with OpenImageIO (ImageBufAlgo::compare) for `buffy compare` and the scene
// suite. A pixel fails when any channel differs by more than failthresh; the comparison passes
// when at most failpercent of the pixels fail. The difference image is |A - B| scaled so the
// largest difference is white (or by an explicit scale); with an alpha channel, each colour
// channel shows max(|dC|, |dA|) and the diff has no alpha, so coverage changes are visible.
#include "dice/output/image_compare.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>

namespace dice {

namespace {

bool read_image(const std::string& path, OIIO::ImageBuf& buf, std::string& error) {
  buf.reset(path);
  if (!buf.read(0, 0, true, OIIO::TypeDesc::FLOAT)) {
    std::string msg = buf.geterror();
    if (msg.empty()) msg = "cannot read the image";
    error = path + ": " + msg;
    return false;
  }
  return true;
}

bool write_diff(const OIIO::ImageBuf& a, const OIIO::ImageBuf& b, const CompareResult& r,
                const CompareOptions& opt, std::string& error) {
  OIIO::ImageBuf diff = OIIO::ImageBufAlgo::absdiff(a, b);
  if (diff.has_error()) {
    error = "difference image: " + diff.geterror();
    return false;
  }
  float scale = opt.diff_scale;
  if (!(scale > 0.0f)) {
    scale = r.max_error > 0 ? float(1.0 / r.max_error) : 1.0f;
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
  const std::string& f = opt.diff_file;
  const bool exr = f.size() >= 4 && f.compare(f.size() - 4, 4, ".exr") == 0;
  out.set_write_format(exr ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8);
  if (!out.write(f)) {
    error = f + ": " + out.geterror();
    return false;
  }
  return true;
}

}  // namespace

CompareResult compare_images(const std::string& a_path, const std::string& b_path,
                             const CompareOptions& opt) {
  CompareResult r;
  try {
    OIIO::ImageBuf a, b;
    if (!read_image(a_path, a, r.error) || !read_image(b_path, b, r.error)) return r;
    const OIIO::ImageSpec& sa = a.spec();
    const OIIO::ImageSpec& sb = b.spec();
    if (sa.width != sb.width || sa.height != sb.height) {
      r.error = "images differ in size: " + a_path + " is " + std::to_string(sa.width) + "x" +
                std::to_string(sa.height) + ", " + b_path + " is " + std::to_string(sb.width) +
                "x" + std::to_string(sb.height);
      return r;
    }
    if (sa.nchannels != sb.nchannels) {
      r.error = "images differ in channels: " + a_path + " has " + std::to_string(sa.nchannels) +
                ", " + b_path + " has " + std::to_string(sb.nchannels);
      return r;
    }
    // Compare pixel for pixel even when the data windows' origins differ.
    if (sa.x != sb.x || sa.y != sb.y) {
      b.set_origin(sa.x, sa.y);
    }
    const OIIO::ImageBufAlgo::CompareResults cr =
        OIIO::ImageBufAlgo::compare(a, b, opt.failthresh, opt.warnthresh);
    // CompareResults::error is also set merely because pixels failed (OIIO 2.4), so a real
    // failure is recognised by the buffers' own error state.
    if (cr.error && (a.has_error() || b.has_error())) {
      r.error = "comparison failed: " + a.geterror() + b.geterror();
      return r;
    }
    r.ok = true;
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
    const double npix = double(sa.width) * double(sa.height);
    r.fail_percent = npix > 0 ? 100.0 * double(cr.nfail) / npix : 0.0;
    r.pass = r.fail_percent <= double(opt.failpercent);
    if (!opt.diff_file.empty()) {
      std::string err;
      r.diff_written = write_diff(a, b, r, opt, err);
      if (!r.diff_written) r.error = err;
    }
  } catch (const std::exception& e) {
    r.ok = false;
    r.error = e.what();
  }
  return r;
}

}  // namespace dice
