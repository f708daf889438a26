// Writes a finished Framebuffer, one display at a time: gather the display's channels per pixel,
// quantize (with deterministic dither) to the data type the Quantize settings imply, then
// dice::write_image (TIFF, PNG, OpenEXR directly; other formats through the OpenImageIO plugin).
// See dice/output/display.h.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>

#include "dice/output/display.h"
#include "dice/output/framebuffer.h"
#include "dice/output/image_file.h"
#include "dice/output/maps.h"

namespace dice {

namespace {

enum class Store { u8, u16, u32, f32 };

Store store_for(const Quantize& q) {
  if (q.one == 0) return Store::f32;
  const int hi = std::max(q.min, q.max);
  if (hi <= 255) return Store::u8;
  if (hi <= 65535) return Store::u16;
  return Store::u32;
}

PixelType type_of(Store s) {
  switch (s) {
    case Store::u8: return PixelType::u8;
    case Store::u16: return PixelType::u16;
    case Store::u32: return PixelType::u32;
    case Store::f32: return PixelType::f32;
  }
  return PixelType::f32;
}

ImageFormat format_of(DisplayDriver d) {
  switch (d) {
    case DisplayDriver::openexr: return ImageFormat::openexr;
    case DisplayDriver::png: return ImageFormat::png;
    case DisplayDriver::jpeg: return ImageFormat::other;
    case DisplayDriver::tiff:
    case DisplayDriver::zfile:
    case DisplayDriver::shadow:
    case DisplayDriver::framebuffer: return ImageFormat::tiff;
  }
  return ImageFormat::tiff;
}

// zfile / shadow: the depth plane with the camera's matrices (dice/output/display.h).
bool write_depth_map(const Framebuffer& fb, const DisplayRequest& d, const std::string& path,
                     const OutputErrorFn& error) {
  auto fail = [&](const std::string& msg) {
    if (error) error(msg);
    return false;
  };
  const PixelRect win = fb.data_window();
  const int w = win.width(), h = win.height();
  if (w <= 0 || h <= 0) return fail("display \"" + d.name + "\": the image is empty (crop window)");
  ImageLayout layout;
  layout.width = w;
  layout.height = h;
  layout.channels = 1;
  layout.channel_names = {"z"};
  layout.x = win.x0;
  layout.y = win.y0;
  layout.full_width = fb.full_width();
  layout.full_height = fb.full_height();
  layout.has_matrices = true;
  std::copy_n(fb.options().world_to_camera, 16, layout.world_to_camera.begin());
  std::copy_n(fb.options().world_to_screen, 16, layout.world_to_screen.begin());
  std::vector<float> z(size_t(w) * size_t(h));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float v = fb.z_at(win.x0 + x, win.y0 + y);
      z[size_t(y) * size_t(w) + size_t(x)] = std::isfinite(v) ? v : std::numeric_limits<float>::max();
    }
  std::string err;
  if (d.driver == DisplayDriver::zfile) {
    // A scanline TIFF whatever the name says (MakeShadow's input).
    return write_image(path, ImageFormat::tiff, layout, PixelType::f32, z.data(), err) ||
           fail("cannot write " + path + ": " + err);
  }
  const std::string tmp = path + ".buffy-tmp.tif";
  if (!write_image(tmp, ImageFormat::tiff, layout, PixelType::f32, z.data(), err))
    return fail("cannot write " + path + ": " + err);
  MapRequest r;
  r.kind = MapKind::shadow;
  r.inputs = {tmp};
  r.output = path;
  r.search = {""};
  const bool ok = make_map(r, err);
  std::error_code ec;
  std::filesystem::remove(tmp, ec);
  return ok || fail("display \"" + d.name + "\": " + err);
}

DisplayDriver driver_for_file(const DisplayRequest& d, const std::string& path) {
  if (d.driver != DisplayDriver::framebuffer) return d.driver;
  std::string ext = path.substr(path.find_last_of('.') == std::string::npos ? path.size()
                                                                             : path.find_last_of('.') + 1);
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (ext == "exr") return DisplayDriver::openexr;
  if (ext == "png") return DisplayDriver::png;
  if (ext == "jpg" || ext == "jpeg") return DisplayDriver::jpeg;
  return DisplayDriver::tiff;
}

}  // namespace

bool write_display_file(const Framebuffer& fb, const DisplayRequest& d, const std::string& path,
                        const OutputErrorFn& error) {
  auto fail = [&](const std::string& msg) {
    if (error) error(msg);
    return false;
  };
  if (d.channels.empty()) return fail("display \"" + d.name + "\" has no channels");
  if (d.driver == DisplayDriver::zfile || d.driver == DisplayDriver::shadow)
    return write_depth_map(fb, d, path, error);
  const DisplayDriver driver = driver_for_file(d, path);
  const HiderOptions& opt = fb.options();
  const bool z_only = std::all_of(d.channels.begin(), d.channels.end(), [](const DisplayChannel& c) {
    return c.kind == DisplayChannel::Kind::z;
  });
  const Quantize q_colour = d.quantize && !z_only ? *d.quantize : opt.quantize_rgba;
  const Quantize q_depth = d.quantize && z_only ? *d.quantize : opt.quantize_z;

  // Per channel: its data type and where its values come from.
  const int nch = int(d.channels.size());
  std::vector<Store> stores(static_cast<size_t>(nch));
  std::vector<int> aov_index(size_t(nch), -1);
  for (int c = 0; c < nch; ++c) {
    const DisplayChannel& ch = d.channels[size_t(c)];
    switch (ch.kind) {
      case DisplayChannel::Kind::z: stores[size_t(c)] = store_for(q_depth); break;
      case DisplayChannel::Kind::id: stores[size_t(c)] = d.id_as_float ? Store::f32 : Store::u32; break;
      case DisplayChannel::Kind::aov:
        aov_index[size_t(c)] = find_aov(fb.aovs(), ch.aov);
        if (aov_index[size_t(c)] < 0)
          return fail("display \"" + d.name + "\": output variable \"" + ch.aov +
                      "\" was not rendered (it is missing from the frame's AOV list)");
        stores[size_t(c)] = store_for(q_colour);
        break;
      default: stores[size_t(c)] = store_for(q_colour); break;
    }
  }
  const bool has_id = std::any_of(d.channels.begin(), d.channels.end(), [](const DisplayChannel& c) {
    return c.kind == DisplayChannel::Kind::id;
  });
  if (has_id && !d.id_as_float && (driver == DisplayDriver::png || driver == DisplayDriver::jpeg))
    return fail("display \"" + d.name + "\": an \"id\" output needs 32-bit channels (tiff or openexr)");
  // OpenEXR holds float and uint32 only: colour goes out as float there.
  if (driver == DisplayDriver::openexr)
    for (int c = 0; c < nch; ++c)
      if (stores[size_t(c)] == Store::u8 || stores[size_t(c)] == Store::u16) stores[size_t(c)] = Store::f32;
  Store store = stores[0];
  for (Store s : stores)
    if (s != store) store = Store::f32;  // mixed: everything float, unquantized
  if (store == Store::u32 && !has_id && driver != DisplayDriver::tiff) store = Store::f32;

  const PixelRect win = fb.data_window();
  const int w = win.width(), h = win.height();
  if (w <= 0 || h <= 0) return fail("display \"" + d.name + "\": the image is empty (crop window)");
  const size_t n = size_t(w) * size_t(h) * size_t(nch);
  const bool integer = store != Store::f32;
  // The pixels in the type they are written as (one buffer filled, no conversion pass).
  std::vector<float> fvals;           // float channels
  std::vector<std::uint8_t> bytes;    // quantized to 8 bits
  std::vector<std::uint16_t> words;   // quantized to 16 bits
  std::vector<std::uint32_t> ivals;   // exact ids / quantized to 32 bits
  if (!integer)
    fvals.resize(n);
  else if (store == Store::u8)
    bytes.resize(n);
  else if (store == Store::u16)
    words.resize(n);
  else
    ivals.resize(n);
  // Values fit the store (store_for: quantize's range within it; ids only in u32).
  auto put = [&](size_t at, std::uint32_t v) {
    if (store == Store::u8)
      bytes[at] = std::uint8_t(v);
    else if (store == Store::u16)
      words[at] = std::uint16_t(v);
    else
      ivals[at] = v;
  };
  size_t o = 0;
  for (int y = win.y0; y < win.y1; ++y)
    for (int x = win.x0; x < win.x1; ++x) {
      const float* rgba = fb.rgba_at(x, y);
      for (int c = 0; c < nch; ++c, ++o) {
        const DisplayChannel& ch = d.channels[size_t(c)];
        float v = 0.0f;
        const Quantize* q = &q_colour;
        switch (ch.kind) {
          case DisplayChannel::Kind::r: v = rgba[0]; break;
          case DisplayChannel::Kind::g: v = rgba[1]; break;
          case DisplayChannel::Kind::b: v = rgba[2]; break;
          case DisplayChannel::Kind::a: v = rgba[3]; break;
          case DisplayChannel::Kind::z:
            v = fb.z_at(x, y);
            if (!std::isfinite(v)) v = std::numeric_limits<float>::max();
            q = &q_depth;
            break;
          case DisplayChannel::Kind::id:
            if (integer) {
              put(o, fb.id_at(x, y));
              continue;
            }
            v = float(fb.id_at(x, y));
            q = nullptr;
            break;
          case DisplayChannel::Kind::aov:
            v = fb.aov_at(aov_index[size_t(c)], ch.component, x, y);
            break;
        }
        if (integer) {
          const float qv = quantize_value(v, *q, q->dither != 0.0f ? dither_noise(x, y, c, opt.seed) : 0.0f);
          put(o, std::uint32_t(std::max(0.0f, qv)));
        } else {
          fvals[o] = v;
        }
      }
    }

  ImageLayout layout;
  layout.width = w;
  layout.height = h;
  layout.channels = nch;
  // PNG and JPEG have no origin.
  const bool origin = driver == DisplayDriver::tiff || driver == DisplayDriver::openexr;
  layout.x = origin ? (d.origin ? (*d.origin)[0] : win.x0) : 0;
  layout.y = origin ? (d.origin ? (*d.origin)[1] : win.y0) : 0;
  layout.full_width = fb.full_width();
  layout.full_height = fb.full_height();
  for (int c = 0; c < nch; ++c) {
    layout.channel_names.push_back(d.channels[size_t(c)].name);
    if (d.channels[size_t(c)].kind == DisplayChannel::Kind::a) layout.alpha_channel = c;
  }
  if (driver == DisplayDriver::jpeg) layout.format_name = "jpeg";
  std::string err;
  bool ok;
  const ImageFormat format = format_of(driver);
  if (!integer) {
    ok = write_image(path, format, layout, PixelType::f32, fvals.data(), err);
  } else if (store == Store::u8) {
    ok = write_image(path, format, layout, PixelType::u8, bytes.data(), err);
  } else if (store == Store::u16) {
    ok = write_image(path, format, layout, PixelType::u16, words.data(), err);
  } else {
    ok = write_image(path, format, layout, type_of(store), ivals.data(), err);
  }
  return ok || fail("cannot write " + path + ": " + err);
}

bool write_display(const Framebuffer& fb, const DisplayRequest& d,
                   const FramebufferDisplayFn& fb_display, const OutputErrorFn& error,
                   const std::string& folder) {
  if (d.driver == DisplayDriver::framebuffer && fb_display) {
    fb_display(fb, d);
    return true;
  }
  std::string path = d.file_name.empty() ? d.name : d.file_name;
  if (!folder.empty() && !path.empty() && path[0] != '/') path = folder + "/" + path;
  try {
    return write_display_file(fb, d, path, error);
  } catch (const std::exception& e) {
    if (error) error("cannot write " + path + ": " + e.what());
    return false;
  }
}

}  // namespace dice
