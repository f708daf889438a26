// Making texture, environment and shadow map files (RISpec 3.2.1 §7.1: MakeTexture,
// MakeLatLongEnvironment, MakeCubeFaceEnvironment, MakeShadow, and the 3.1 MakeBump) through
// OpenImageIO's ImageBufAlgo::make_texture: tiled (64x64), MIP-mapped TIFF files whatever the
// output name's extension, which slander's TextureAccess reads.
//
//   texture    wrap modes "black" | "periodic" | "clamp" (stored as the file's "wrapmodes");
//              the filter ("box", "triangle", "catmull-rom", "b-spline", "gaussian", "sinc",
//              also OIIO's own names) is the one that resamples each MIP level (OIIO sizes it
//              per level, so swidth/twidth do not change the file).
//   latlong    a lat-long image → environment map: +z up, s = 0.5 + atan2(y, x) / 2π,
//              t = acos(z) / π (OIIO's "latlong_up" "z" convention, which TextureAccess sets;
//              it is also Aqsis' and Pixie's).
//   cubeface   six images (px nx py ny pz nz, RISpec's orientation table, `fov` the full field
//              of view of each face) → resampled here into a lat-long environment map (face
//              selection by the major axis and the seams are done once, at make time; lookups
//              then go through OIIO's lat-long environment filtering). 4 lat-long texels per
//              face texel along the equator (at most 8192 wide), 3x3 supersampled.
//   shadow     a depth image (one float channel, camera-space z of the light's camera) with the
//              "worldtocamera" / "worldtoscreen" matrices (as the zfile driver writes them) →
//              a shadow map; the matrices are carried over, a depth image without them is an
//              error.
//   bump       MakeBump: a height map → OIIO's bump map with slopes (6 channels).
//
// Relative input names are looked up in `search` (in order; "" = the current directory);
// the output is written where its name says (relative: the current directory).
#pragma once

#include <string>
#include <vector>

namespace dice {

enum class MapKind { texture, latlong, cubeface, shadow, bump };

struct MapRequest {
  MapKind kind = MapKind::texture;
  std::vector<std::string> inputs;  // 1 picture; cubeface: 6 (px nx py ny pz nz)
  std::string output;
  std::string swrap = "black", twrap = "black";
  std::string filter = "box";
  float swidth = 1.0f, twidth = 1.0f;
  float fov = 90.0f;                // cubeface only, degrees
  // Parameter-list extras: "compression" (e.g. "zip", "lzw", "none"), "format" (stored data
  // type: "" = as the input, "uint8", "uint16", "half", "float").
  std::string compression = "zip";
  std::string format;
  std::vector<std::string> search;
};

// Makes the file. Returns false with a one-line reason (no file name prefix) in `error`.
bool make_map(const MapRequest& request, std::string& error);

// The file a relative or absolute input name refers to, looked up in `search`; "" if none.
std::string find_map_input(const std::string& name, const std::vector<std::string>& search);

// OIIO's name for a RenderMan filter name ("b-spline" → "bspline"), or "" if unknown.
std::string oiio_filter_name(const std::string& renderman_name);

}  // namespace dice
