// Displays: `Display "name" "type" "mode" ...params` turned into image files (through
// OpenImageIO's ImageOutput) or handed to the viewer (type "framebuffer").
//   type   "file" (by the name's extension; no known extension: tiff), "tiff"/"tif",
//          "openexr"/"exr", "png", "jpeg"/"jpg", "framebuffer", "zfile", "shadow" (depth maps
//          for shadow(), see DisplayDriver). Other names: an error.
//   mode   comma-separated parts, each one of rgb, rgba, a, z, rgbz, rgbaz, az, "id" (the
//          picked object id), or an AOV name ("N", "s", a shader output variable) whose type
//          comes from the caller's lookup (Declare / shader outputs) or the standard globals.
//   name   "+name" adds a display instead of replacing the displays (the SceneBuilder keeps the
//          list; `additional` records the '+'). Files get the name's extension appended when it
//          has none for the chosen driver (e.g. "out" with "tiff" -> "out.tif").
// Quantization (HiderOptions::quantize_rgba for colour/alpha/AOVs, quantize_z for z, or the
// display's own "quantize"/"dither" parameters) picks the data type: one == 0 float, max <= 255
// uint8, max <= 65535 uint16, else uint32. When one file mixes float and integer channels, all
// are written as float (unquantized). The "id" channel is uint32, or float with "idtype" "float";
// png and jpeg cannot hold uint32, so an id there is an error. jpeg and png cannot hold float:
// float channels are converted by OpenImageIO (clamped to [0,1]).
// "framebuffer" displays go to the viewer's callback; headless (no callback) they are written as
// a file named after the display name (tiff if the name has no image extension).
#pragma once

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dice/output/aov.h"
#include "dice/output/hider_options.h"

namespace dice {

class Framebuffer;

// zfile: the depth (one float channel "z", camera-space z of this frame's camera) with the
// frame's "worldtocamera" and "worldtoscreen" matrices, a scanline TIFF whatever the name says
// (MakeShadow's input). shadow: the same depths written directly as a tiled shadow map
// (dice/output/maps.h). Both need a "z" in the mode and write only the depth.
enum class DisplayDriver { framebuffer, tiff, openexr, png, jpeg, zfile, shadow };

// One channel (or group of channels) of a display, in file order.
struct DisplayChannel {
  enum class Kind { r, g, b, a, z, id, aov } kind = Kind::r;
  std::string aov;     // for Kind::aov: the AOV's name
  int component = 0;   // for Kind::aov: which component
  std::string name;    // channel name in the file: R G B A Z id, "N.x", "s", ...
};

struct DisplayRequest {
  // As written in the RIB (name without the leading '+').
  std::string name;
  std::string type;
  std::string mode;
  bool additional = false;
  // Optional parameters, copied from the Display's parameter list by the SceneBuilder.
  std::optional<Quantize> quantize;          // "quantize" [one min max] (+ "dither" [amp])
  std::optional<std::array<int, 2>> origin;  // "origin" [x y]: the image's pixel origin
  bool id_as_float = false;                  // "idtype" "float"

  // Filled by resolve_display():
  DisplayDriver driver = DisplayDriver::tiff;
  std::string file_name;                 // file written (framebuffer: the headless fallback)
  std::vector<DisplayChannel> channels;  // in file order
  std::vector<AovSpec> aovs;             // AOVs this display needs
};

// Number of components of a named output variable (0: unknown). The SceneBuilder answers from
// its Declare table and the shaders' output parameters; standard globals are known already.
using AovLookup = std::function<int(std::string_view name)>;

// Components of the standard globals usable as AOVs (P N Ng I dPdu dPdv Cs Os Ci Oi: 3;
// s t u v du dv: 1), 0 otherwise.
int standard_aov_components(std::string_view name);

// Parses `name` (leading '+'), `type` and `mode` of a request whose name/type/mode are set.
// On failure returns false and sets `error` (for example: unknown display type "gif").
bool resolve_display(DisplayRequest& d, const AovLookup& lookup, std::string& error);

// Every AOV the displays need, each once, in first-seen order (the AovSpec list to give the
// SampleBuffer and Framebuffer). Conflicting component counts: the larger wins.
std::vector<AovSpec> aovs_for_displays(const std::vector<DisplayRequest>& displays);

// RISpec quantization: clamp(round(one*v + dither*r), min, max), r in [-1,1] (returned as a
// float holding an integer). With one == 0, v itself.
float quantize_value(float v, const Quantize& q, float r);
// The deterministic dither value in [-1,1] for channel c of pixel (x, y).
float dither_noise(int x, int y, int c, unsigned seed);

using OutputErrorFn = std::function<void(const std::string& message)>;
// The viewer's framebuffer display: receives the finished frame.
using FramebufferDisplayFn = std::function<void(const Framebuffer&, const DisplayRequest&)>;

// Writes one resolved display: to `fb_display` for the framebuffer driver when given, else to
// d.file_name (relative to the current folder, or `folder` when not empty). Returns false and
// reports through `error` (e.g. "cannot write out.png: ..."). Never throws.
bool write_display(const Framebuffer& fb, const DisplayRequest& d,
                   const FramebufferDisplayFn& fb_display, const OutputErrorFn& error,
                   const std::string& folder = {});

// Writes `d`'s channels of `fb` to `path` with the driver's format.
bool write_display_file(const Framebuffer& fb, const DisplayRequest& d, const std::string& path,
                        const OutputErrorFn& error);

}  // namespace dice
