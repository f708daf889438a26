// The plugin's make_map: texture, environment, shadow and bump maps through OIIO's
// ImageBufAlgo::make_texture (the RenderMan side, dice/src/output/make_maps.cpp, has checked
// the request and found the pictures).
#include <OpenImageIO/filter.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "plugin_impl.h"

namespace buffy_oiio {

namespace {

namespace IBA = OIIO::ImageBufAlgo;

// One cube face: where its image looks (RISpec §7.1.2's orientation table).
struct Face {
  float forward[3], up[3], right[3];
};
constexpr Face kFaces[6] = {
    {{1, 0, 0}, {0, 1, 0}, {0, 0, -1}},   // px
    {{-1, 0, 0}, {0, 1, 0}, {0, 0, 1}},   // nx
    {{0, 1, 0}, {0, 0, -1}, {1, 0, 0}},   // py
    {{0, -1, 0}, {0, 0, 1}, {1, 0, 0}},   // ny
    {{0, 0, 1}, {0, 1, 0}, {1, 0, 0}},    // pz
    {{0, 0, -1}, {0, 1, 0}, {-1, 0, 0}},  // nz
};

float dot(const float* a, const float* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// Six faces → one lat-long image in OIIO's z-up convention.
bool cube_to_latlong(const std::vector<std::string>& files, float fov, OIIO::ImageBuf& out,
                     std::string& error) {
  OIIO::ImageBuf faces[6];
  for (int f = 0; f < 6; ++f)
    if (!read_float_image(files[size_t(f)], faces[f], error)) return false;
  const int fw = faces[0].spec().width, fh = faces[0].spec().height;
  const int nch = faces[0].nchannels();
  for (int f = 1; f < 6; ++f) {
    if (faces[f].spec().width != fw || faces[f].spec().height != fh || faces[f].nchannels() != nch) {
      error = "cube faces differ in size or channels (\"" + files[0] + "\" is " +
              std::to_string(fw) + "x" + std::to_string(fh) + "x" + std::to_string(nch) + ", \"" +
              files[size_t(f)] + "\" is " + std::to_string(faces[f].spec().width) + "x" +
              std::to_string(faces[f].spec().height) + "x" + std::to_string(faces[f].nchannels()) + ")";
      return false;
    }
  }
  if (!(fov > 0.0f && fov < 180.0f)) {
    error = "cube face field of view must be in (0, 180) degrees, not " + std::to_string(fov);
    return false;
  }
  const int width = std::clamp(4 * std::max(fw, fh) * 2, 64, 8192) / 2 * 2;
  const int height = width / 2;
  OIIO::ImageSpec spec(width, height, nch, OIIO::TypeFloat);
  spec.channelnames = faces[0].spec().channelnames;
  spec.alpha_channel = faces[0].spec().alpha_channel;
  out.reset(spec);
  const float k = 1.0f / std::tan(0.5f * fov * float(M_PI) / 180.0f);
  constexpr int kSuper = 3;
  std::vector<float> px(static_cast<size_t>(nch)), acc(static_cast<size_t>(nch));
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      std::fill(acc.begin(), acc.end(), 0.0f);
      for (int sy = 0; sy < kSuper; ++sy) {
        for (int sx = 0; sx < kSuper; ++sx) {
          const float s = (float(x) + (float(sx) + 0.5f) / kSuper) / float(width);
          const float t = (float(y) + (float(sy) + 0.5f) / kSuper) / float(height);
          const float phi = (s - 0.5f) * 2.0f * float(M_PI), theta = t * float(M_PI);
          const float d[3] = {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                              std::cos(theta)};
          // The face whose forward axis is the direction's major axis.
          int axis = 0;
          for (int c = 1; c < 3; ++c)
            if (std::fabs(d[c]) > std::fabs(d[axis])) axis = c;
          const int f = 2 * axis + (d[axis] < 0 ? 1 : 0);
          const Face& face = kFaces[f];
          const float fwd = dot(d, face.forward);
          const float a = dot(d, face.right) / fwd * k, b = dot(d, face.up) / fwd * k;
          faces[f].interppixel_NDC(0.5f + 0.5f * a, 0.5f - 0.5f * b, px.data(),
                                   OIIO::ImageBuf::WrapClamp);
          for (int c = 0; c < nch; ++c) acc[size_t(c)] += px[size_t(c)];
        }
      }
      for (int c = 0; c < nch; ++c) acc[size_t(c)] /= float(kSuper * kSuper);
      out.setpixel(x, y, acc.data(), nch);
    }
  }
  return true;
}

// The depth channel of a depth image: "Z"/"z"/"depth" if named, else the first.
bool depth_channel(OIIO::ImageBuf& buf, std::string& error) {
  if (buf.nchannels() == 1) return true;
  int c = 0;
  for (int i = 0; i < buf.nchannels(); ++i) {
    const std::string& n = buf.spec().channelnames[size_t(i)];
    if (n == "Z" || n == "z" || n == "depth") c = i;
  }
  OIIO::ImageBuf one;
  const int order[] = {c};
  if (!IBA::channels(one, buf, 1, order)) {
    error = "cannot take the depth channel: " + one.geterror();
    return false;
  }
  one.specmod().extra_attribs = buf.spec().extra_attribs;
  buf = std::move(one);
  return true;
}

}  // namespace

bool oiio_known_filter(const std::string& name) {
  for (int i = 0, n = OIIO::Filter2D::num_filters(); i < n; ++i) {
    OIIO::FilterDesc d;
    OIIO::Filter2D::get_filterdesc(i, &d);
    if (name == d.name) return true;
  }
  return false;
}

bool oiio_make_map(const MapJob& r, std::string& error) {
  const size_t want = r.kind == MapJob::Kind::cubeface ? 6 : 1;
  if (r.files.size() != want) {
    error = "expected " + std::to_string(want) + " input picture(s)";
    return false;
  }
  OIIO::ImageSpec config;
  config.tile_width = config.tile_height = 64;
  config.tile_depth = 1;
  config.attribute("maketx:fileformatname", "tiff");
  config.attribute("compression", r.compression.empty() ? "zip" : r.compression);
  config.attribute("maketx:filtername", r.filter);
  if (!r.format.empty()) {
    const OIIO::TypeDesc t(r.format);
    if (t == OIIO::TypeUnknown) {
      error = "unknown \"format\" \"" + r.format + "\" (known: uint8, uint16, half, float)";
      return false;
    }
    config.format = t;
  }

  IBA::MakeTextureMode mode = IBA::MakeTxTexture;
  OIIO::ImageBuf src;
  const std::vector<std::string>& files = r.files;
  switch (r.kind) {
    case MapJob::Kind::texture:
      config.attribute("wrapmodes", r.wrapmodes);
      if (!read_float_image(files[0], src, error)) return false;
      break;
    case MapJob::Kind::latlong:
      mode = IBA::MakeTxEnvLatl;
      if (!read_float_image(files[0], src, error)) return false;
      break;
    case MapJob::Kind::cubeface:
      mode = IBA::MakeTxEnvLatl;
      if (!cube_to_latlong(files, r.fov, src, error)) return false;
      break;
    case MapJob::Kind::shadow: {
      mode = IBA::MakeTxShadow;
      if (!read_float_image(files[0], src, error)) return false;
      const OIIO::ParamValue* c = src.spec().find_attribute("worldtocamera", OIIO::TypeMatrix);
      const OIIO::ParamValue* s = src.spec().find_attribute("worldtoscreen", OIIO::TypeMatrix);
      if (!c || !s) {
        error = "\"" + files[0] +
                "\" has no worldtocamera/worldtoscreen matrices (render it with Display \"zfile\")";
        return false;
      }
      config.attribute("worldtocamera", OIIO::TypeMatrix, c->data());
      config.attribute("worldtoscreen", OIIO::TypeMatrix, s->data());
      if (!depth_channel(src, error)) return false;
      if (r.format.empty()) config.format = OIIO::TypeFloat;
      break;
    }
    case MapJob::Kind::bump:
      mode = IBA::MakeTxBumpWithSlopes;
      config.attribute("wrapmodes", r.wrapmodes);
      if (!read_float_image(files[0], src, error)) return false;
      break;
  }
  // Keep the pictures' data type unless told otherwise (they were read as float).
  if (r.format.empty() && r.kind != MapJob::Kind::shadow) {
    OIIO::ImageBuf first(files[0]);
    if (first.init_spec(files[0], 0, 0)) config.format = first.nativespec().format;
  }

  std::ostringstream log;
  if (!IBA::make_texture(mode, src, r.output, config, &log)) {
    std::string msg = OIIO::geterror();
    if (msg.empty()) msg = log.str();
    while (!msg.empty() && (msg.back() == '\n' || msg.back() == ' ')) msg.pop_back();
    // OIIO repeats some messages as "X : X".
    if (const size_t mid = msg.find(" : "); mid != std::string::npos && msg.substr(0, mid) == msg.substr(mid + 3))
      msg.resize(mid);
    error = "cannot make \"" + r.name + "\": " + (msg.empty() ? "OpenImageIO failed" : msg);
    return false;
  }
  return true;
}

}  // namespace buffy_oiio
