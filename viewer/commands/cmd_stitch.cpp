// buffy stitch TILE.exr... [-o OUT] [--list FILE]...
// Reassembles the tiles `buffy render --tile I/N` wrote (NAME.tileI.exr) into the displays an
// unsplit render of the frame writes, bit for bit (dice/tile.h). Tiles of several frames may be
// given at once: each image is stitched from its own tiles. --list names a file holding tile
// paths, one per line (what `buffy farm`'s stitch job passes). -o renames the primary display
// (as `buffy render -o` does), for the tiles of one image only. Exit code 0 when every image was
// complete and written, 1 otherwise (a missing tile is named with the command that renders it).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <fstream>

#include "command.h"
#include "dice/tile.h"

namespace buffy::cmd_stitch {
namespace {

struct Args {
  std::vector<std::string> tiles;
  std::vector<std::string> lists;
  std::string output;
};

int run_stitch(const Args& args) {
  std::vector<std::string> tiles = args.tiles;
  for (const std::string& list : args.lists) {
    std::ifstream in(list);
    if (!in) {
      std::fprintf(stderr, "buffy stitch: cannot read the tile list %s\n", list.c_str());
      return 1;
    }
    std::string line;
    while (std::getline(in, line))
      if (!line.empty()) tiles.push_back(line);
  }
  dice::StitchSettings s;
  s.primary_output = args.output;
  s.message = [](const std::string& m) { std::fprintf(stderr, "buffy stitch: %s\n", m.c_str()); };
  std::vector<std::string> written;
  const bool ok = dice::stitch_tiles(tiles, s, written);
  for (const std::string& w : written) std::fprintf(stderr, "buffy stitch: wrote %s\n", w.c_str());
  return ok ? 0 : 1;
}

buffy::CommandRegistration reg{
    "stitch", "reassemble the tiles of buffy render --tile into the frame's images",
    [](CLI::App& sub) {
      auto args = std::make_shared<Args>();
      sub.add_option("tiles", args->tiles, "tile files (NAME.tileI.exr)");
      sub.add_option("--list", args->lists, "a file listing tile files, one per line");
      sub.add_option("-o,--output", args->output, "file name of the primary display");
      return std::function<int()>([args] { return run_stitch(*args); });
    }};

}  // namespace
}  // namespace buffy::cmd_stitch
