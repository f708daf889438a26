// The SessionEngine of `buffy view --image`: one SL surface or imager shader over the pixels of
// images, as `buffy imgshade` runs it (imgshade/image_shade.h). The "render" is imgshade's output
// (Ci, mean Oi), shaded tile by tile on a worker thread; the whole image is one object (id 1)
// whose grids are imgshade's tiles, each with the globals imgshade gives it, run under slander's
// debug Execution. Picking a pixel picks its tile (the grid) and its point.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "viewer/debug_session.h"

namespace buffy::viewer {

struct ImageDebugOptions {
  // "[NAME=]FILE": texture NAME, default in0, in1, ... by position.
  std::vector<std::string> inputs;
  // NAME, VALUE as text (imgshade's --param).
  std::vector<std::pair<std::string, std::string>> params;
  int xres = 0, yres = 0;  // 0: the first input's size
  int tile = 32;           // tile edge in pixels
  std::vector<std::string> include_paths;
};

// The most tiles (grids) the debugger takes; a larger image wants a larger tile.
constexpr int kMaxImageDebugTiles = 4096;

std::unique_ptr<SessionEngine> make_image_engine(ImageDebugOptions options, MessageSink sink);

}  // namespace buffy::viewer
