// Display requests: driver from type/extension, mode parsed into channels and AOVs, and the
// RISpec quantizer (see dice/output/display.h). Writing the files is display_write.cpp.
#include "dice/output/display.h"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "sample_hash.h"

namespace dice {

namespace {

std::string lower(std::string_view s) {
  std::string r(s);
  for (char& c : r) c = char(std::tolower(static_cast<unsigned char>(c)));
  return r;
}

std::string trim(std::string_view s) {
  size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return std::string(s.substr(b, e - b));
}

// The extension of the last path component, lower case, without the dot ("" if none).
std::string extension_of(const std::string& name) {
  const size_t slash = name.find_last_of("/\\");
  const size_t dot = name.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash) || dot + 1 >= name.size())
    return {};
  return lower(name.substr(dot + 1));
}

bool driver_from_extension(const std::string& ext, DisplayDriver& out) {
  if (ext == "tif" || ext == "tiff") out = DisplayDriver::tiff;
  else if (ext == "exr") out = DisplayDriver::openexr;
  else if (ext == "png") out = DisplayDriver::png;
  else if (ext == "jpg" || ext == "jpeg") out = DisplayDriver::jpeg;
  else return false;
  return true;
}

const char* default_extension(DisplayDriver d) {
  switch (d) {
    case DisplayDriver::openexr: return ".exr";
    case DisplayDriver::png: return ".png";
    case DisplayDriver::jpeg: return ".jpg";
    case DisplayDriver::zfile: return ".z";
    case DisplayDriver::shadow: return ".shad";
    case DisplayDriver::tiff:
    case DisplayDriver::framebuffer: return ".tif";
  }
  return ".tif";
}

bool is_geometric(std::string_view name) {
  static constexpr std::string_view kGeom[] = {"P", "N", "Ng", "I", "dPdu", "dPdv", "E", "L"};
  return std::find(std::begin(kGeom), std::end(kGeom), name) != std::end(kGeom);
}

}  // namespace

int standard_aov_components(std::string_view name) {
  static constexpr std::string_view k3[] = {"P", "N", "Ng", "I", "dPdu", "dPdv", "Cs", "Os", "Ci", "Oi"};
  static constexpr std::string_view k1[] = {"s", "t", "u", "v", "du", "dv"};
  if (std::find(std::begin(k3), std::end(k3), name) != std::end(k3)) return 3;
  if (std::find(std::begin(k1), std::end(k1), name) != std::end(k1)) return 1;
  return 0;
}

bool resolve_display(DisplayRequest& d, const AovLookup& lookup, std::string& error) {
  if (!d.name.empty() && d.name[0] == '+') {
    d.name.erase(0, 1);
    d.additional = true;
  }
  if (d.name.empty()) {
    error = "display name is empty";
    return false;
  }
  const std::string type = lower(d.type);
  const std::string ext = extension_of(d.name);
  if (type == "file" || type.empty()) {
    if (!driver_from_extension(ext, d.driver)) d.driver = DisplayDriver::tiff;
  } else if (type == "framebuffer") {
    d.driver = DisplayDriver::framebuffer;
  } else if (type == "tiff" || type == "tif") {
    d.driver = DisplayDriver::tiff;
  } else if (type == "openexr" || type == "exr") {
    d.driver = DisplayDriver::openexr;
  } else if (type == "png") {
    d.driver = DisplayDriver::png;
  } else if (type == "jpeg" || type == "jpg") {
    d.driver = DisplayDriver::jpeg;
  } else if (type == "zfile") {
    d.driver = DisplayDriver::zfile;
  } else if (type == "shadow") {
    d.driver = DisplayDriver::shadow;
  } else {
    error = "unknown display type \"" + d.type +
            "\" (known: file, tiff, openexr, exr, png, jpeg, framebuffer, zfile, shadow)";
    return false;
  }
  d.file_name = d.name;
  DisplayDriver by_ext;
  if (d.driver == DisplayDriver::framebuffer) {
    if (!driver_from_extension(ext, by_ext)) d.file_name += ".tif";
  } else if (ext.empty()) {
    d.file_name += default_extension(d.driver);
  }

  // Mode: comma-separated parts.
  d.channels.clear();
  d.aovs.clear();
  const std::string mode = d.mode.empty() ? std::string("rgba") : d.mode;
  size_t start = 0;
  while (start <= mode.size()) {
    size_t comma = mode.find(',', start);
    if (comma == std::string::npos) comma = mode.size();
    const std::string part = trim(std::string_view(mode).substr(start, comma - start));
    start = comma + 1;
    if (part.empty()) {
      error = "empty part in display mode \"" + d.mode + "\"";
      return false;
    }
    using K = DisplayChannel::Kind;
    static const struct {
      const char* mode;
      const char* channels;
    } kStd[] = {{"rgb", "rgb"}, {"rgba", "rgba"}, {"a", "a"},      {"z", "z"},
                {"rgbz", "rgbz"}, {"rgbaz", "rgbaz"}, {"az", "az"}};
    bool standard = false;
    for (const auto& s : kStd)
      if (part == s.mode) {
        for (const char* c = s.channels; *c; ++c) {
          DisplayChannel ch;
          switch (*c) {
            case 'r': ch.kind = K::r; ch.name = "R"; break;
            case 'g': ch.kind = K::g; ch.name = "G"; break;
            case 'b': ch.kind = K::b; ch.name = "B"; break;
            case 'a': ch.kind = K::a; ch.name = "A"; break;
            default: ch.kind = K::z; ch.name = "Z"; break;
          }
          d.channels.push_back(ch);
        }
        standard = true;
        break;
      }
    if (standard) continue;
    if (part == "id") {
      DisplayChannel ch;
      ch.kind = K::id;
      ch.name = "id";
      d.channels.push_back(ch);
      continue;
    }
    int comps = lookup ? lookup(part) : 0;
    if (comps <= 0) comps = standard_aov_components(part);
    if (comps <= 0) {
      error = "unknown output variable \"" + part + "\" in display mode \"" + d.mode +
              "\" (declare its type, e.g. Declare \"" + part + "\" \"varying color\")";
      return false;
    }
    comps = comps >= 3 ? 3 : 1;
    if (std::none_of(d.aovs.begin(), d.aovs.end(), [&](const AovSpec& a) { return a.name == part; }))
      d.aovs.push_back({part, comps});
    for (int c = 0; c < comps; ++c) {
      DisplayChannel ch;
      ch.kind = K::aov;
      ch.aov = part;
      ch.component = c;
      if (comps == 1) ch.name = part;
      else ch.name = part + (is_geometric(part) ? std::string(".") + "xyz"[c] : std::string(".") + "rgb"[c]);
      d.channels.push_back(ch);
    }
  }
  if (d.driver == DisplayDriver::zfile || d.driver == DisplayDriver::shadow) {
    // Depth maps hold the depth only.
    auto z = std::find_if(d.channels.begin(), d.channels.end(),
                          [](const DisplayChannel& c) { return c.kind == DisplayChannel::Kind::z; });
    if (z == d.channels.end()) {
      error = "a \"" + type + "\" display writes depth: its mode needs \"z\", not \"" + d.mode + "\"";
      return false;
    }
    DisplayChannel only = *z;
    d.channels = {only};
    d.aovs.clear();
  }
  return true;
}

std::vector<AovSpec> aovs_for_displays(const std::vector<DisplayRequest>& displays) {
  std::vector<AovSpec> out;
  for (const DisplayRequest& d : displays)
    for (const AovSpec& a : d.aovs) {
      const int k = find_aov(out, a.name);
      if (k < 0) out.push_back(a);
      else out[size_t(k)].components = std::max(out[size_t(k)].components, a.components);
    }
  return out;
}

float quantize_value(float v, const Quantize& q, float r) {
  if (q.one == 0) return v;
  const int lo = std::min(q.min, q.max), hi = std::max(q.min, q.max);
  double x = std::round(double(q.one) * double(v) + double(q.dither) * double(r));
  if (!(x >= lo)) x = lo;  // NaN goes to min
  if (x > hi) x = hi;
  return float(x);
}

float dither_noise(int x, int y, int c, unsigned seed) {
  return 2.0f * output_detail::hash_unit(x, y, c, 7, seed ^ 0x5bd1e995U) - 1.0f;
}

}  // namespace dice
