// `buffy maketx IN... -o OUT [--envlatl | --envcube | --shadow | --bump] [--swrap W] [--twrap W]
//                [--wrap W] [--filter F] [--fov DEG] [--format T] [--compression C]`
// Makes a tiled, MIP-mapped texture, environment or shadow map, exactly as the RIB requests
// MakeTexture, MakeLatLongEnvironment, MakeCubeFaceEnvironment (six inputs: px nx py ny pz nz)
// and MakeShadow do (dice/output/maps.h). Exit code 1 when the map cannot be made.
#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <memory>
#include <string>
#include <vector>

#include "command.h"
#include "dice/output/maps.h"

namespace buffy::cmd_maketx {
namespace {

struct MaketxArgs {
  std::vector<std::string> inputs;
  std::string output;
  bool envlatl = false, envcube = false, shadow = false, bump = false;
  std::string wrap, swrap = "black", twrap = "black";
  std::string filter = "box";
  float fov = 90.0f;
  std::string format, compression = "zip";
};

int run_maketx(const MaketxArgs& a) {
  if (int(a.envlatl) + int(a.envcube) + int(a.shadow) + int(a.bump) > 1) {
    fmt::print(stderr, "buffy maketx: error: choose one of --envlatl, --envcube, --shadow, --bump\n");
    return 1;
  }
  dice::MapRequest r;
  r.kind = a.envlatl   ? dice::MapKind::latlong
           : a.envcube ? dice::MapKind::cubeface
           : a.shadow  ? dice::MapKind::shadow
           : a.bump    ? dice::MapKind::bump
                       : dice::MapKind::texture;
  r.inputs = a.inputs;
  r.output = a.output;
  r.swrap = a.wrap.empty() ? a.swrap : a.wrap;
  r.twrap = a.wrap.empty() ? a.twrap : a.wrap;
  r.filter = a.filter;
  r.fov = a.fov;
  r.format = a.format;
  r.compression = a.compression;
  r.search = {""};
  std::string err;
  if (!dice::make_map(r, err)) {
    fmt::print(stderr, "buffy maketx: error: {}: {}\n", a.output, err);
    return 1;
  }
  return 0;
}

buffy::CommandRegistration reg{
    "maketx", "make a texture, environment or shadow map (like MakeTexture & co. in RIB)",
    [](CLI::App& sub) {
      auto a = std::make_shared<MaketxArgs>();
      sub.add_option("inputs", a->inputs, "input picture(s); --envcube: px nx py ny pz nz")
          ->required()
          ->check(CLI::ExistingFile);
      sub.add_option("-o,--output", a->output, "the map file to write")->required();
      sub.add_flag("--envlatl", a->envlatl, "a lat-long environment map");
      sub.add_flag("--envcube", a->envcube, "a cube-face environment map from six faces");
      sub.add_flag("--shadow", a->shadow, "a shadow map from a depth image (zfile)");
      sub.add_flag("--bump", a->bump, "a bump map with slopes from a height map");
      sub.add_option("--wrap", a->wrap, "wrap mode for s and t: black, periodic, clamp");
      sub.add_option("--swrap", a->swrap, "wrap mode for s (default black)");
      sub.add_option("--twrap", a->twrap, "wrap mode for t (default black)");
      sub.add_option("--filter", a->filter,
                     "MIP-level filter: box, triangle, catmull-rom, b-spline, gaussian, sinc");
      sub.add_option("--fov", a->fov, "--envcube: each face's full field of view in degrees");
      sub.add_option("--format", a->format, "stored data type: uint8, uint16, half, float");
      sub.add_option("--compression", a->compression, "TIFF compression (default zip)");
      return std::function<int()>([a] { return run_maketx(*a); });
    }};

}  // namespace
}  // namespace buffy::cmd_maketx
