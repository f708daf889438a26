// imgshade: SL over images. Runs a surface or imager shader over every pixel of an output image,
// as one shading grid per tile (derivatives, filterstep and texture filter widths run across the
// tile's pixels), with input images bound as textures by name. `buffy imgshade` is its command
// line; `buffy view --image` debugs one tile of it.
//
// What a shader sees (docs/imgshade.md):
//  * the pixel globals of slander/pixel_space.h: P = raster position of the pixel centre (z 0),
//    u = s = (x + 0.5) / xres, v = t = (y + 0.5) / yres, du = 1/xres, dv = 1/yres;
//  * spaces: "current", "world", "camera", "object" and "shader" are raster space; "raster" too;
//    "NDC" is raster / resolution ((0,0) top left, (1,1) bottom right);
//  * surface shaders: N = Ng = (0,0,-1) (facing the viewer), I = (0,0,1), E = 0,
//    dPdu = (xres,0,0), dPdv = (0,yres,0), Cs = the first input's colour at the pixel and Os its
//    alpha (1, 1 without input);
//  * imager shaders: Ci = the first input's (premultiplied) colour at the pixel, Oi = its alpha,
//    the uniform `alpha` = 1;
//  * inputs as texture maps by name: texture("in0", s, t), texture("in0[3]", s, t) for alpha.
// Output: RGBA = Ci, mean(Oi) (an imager that changes `alpha`: that alpha), plus one channel per
// component of each --aov output variable.
//
// Threads: tiles are shaded in parallel by TBB, one ShadingEngine per worker thread.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "slander/diagnostics.h"
#include "slander/grid.h"
#include "slander/program.h"
#include "slander/shading_engine.h"

namespace imgshade {

struct Input {
  std::string name;  // the texture name shaders use ("in0", ...)
  std::string file;
};

struct Options {
  std::vector<Input> inputs;
  int xres = 0, yres = 0;         // output size; 0: the first input's size
  int tile = 32;                  // tile edge in pixels (a tile is one shading grid)
  int threads = 0;                // 0: TBB's default
  std::vector<std::string> aovs;  // output variables written as extra channels
};

// Inputs from the command line's "[NAME=]FILE" texts: unnamed ones are "in<i>" by position.
std::vector<Input> parse_inputs(const std::vector<std::string>& texts);
// "WxH" (or "WXH") with both in 1..65536; false on anything else.
bool parse_resolution(const std::string& text, int& xres, int& yres);

// Compiles a .sl (giles, in-process) or loads a .slc; errors go to the sink (null on failure).
std::shared_ptr<const slander::Program> load_shader(const std::string& path,
                                                    const std::vector<std::string>& include_paths,
                                                    slander::DiagnosticSink& sink);
// Binds parameter `name` of the instance's shader from text: numbers separated by spaces or
// commas (one number fills every component), or the string itself for string parameters.
bool set_param_text(slander::ShaderInstance& inst, const std::string& name, const std::string& value,
                    std::string* error);

// One image shading job: the shader, its inputs and the output being made.
class ImageJob {
 public:
  ImageJob(std::shared_ptr<const slander::ShaderInstance> shader, Options options,
           slander::DiagnosticSink& sink);
  ~ImageJob();
  ImageJob(const ImageJob&) = delete;
  ImageJob& operator=(const ImageJob&) = delete;

  // Reads the inputs, fixes the resolution, binds the textures, checks the AOVs. Errors (an
  // unreadable input, no resolution, an unknown AOV, a shader that is not surface or imager)
  // are reported to the sink; false then.
  bool prepare();
  int xres() const;
  int yres() const;
  int tile_count() const;
  // Pixel rectangle of tile `index` (row-major over the image).
  void tile_rect(int index, int& x0, int& y0, int& w, int& h) const;
  // The grid of tile `index`, its globals filled (what shade() runs the shader on).
  std::unique_ptr<slander::ShadingGrid> make_grid(int index) const;
  // The services shaders use (texture maps, spaces); for a debugger running a tile itself.
  slander::RendererServices& services();
  const slander::ShaderInstance& shader() const;

  // Shades every tile (in parallel). `progress(done, total)` is called after each tile, from
  // the worker threads one at a time. False if any tile's run failed (its errors were reported;
  // the other tiles are still shaded). `tile_done(index)` (one call at a time, like progress)
  // follows each tile once its pixels are in pixels(): that tile's pixels may be read then.
  bool shade(const std::function<void(int, int)>& progress = {},
             const std::function<void(int)>& tile_done = {});
  // After shade(): channel names and interleaved pixels (xres * yres * channels().size()).
  const std::vector<std::string>& channels() const;
  const std::vector<float>& pixels() const;
  // Writes the output through OpenImageIO (EXR/TIFF/HDR as float, other formats 8 bits).
  bool write(const std::string& file);

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace imgshade
