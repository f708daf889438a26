// The debug session over the image engine (`buffy view --image`): imgshade's tiles as the
// session's grids. The debugger's values at the end of the shader must be `buffy imgshade`'s
// output pixels (the same ImageJob run without the debugger), breakpoints and film strips work
// on an image shader, and the debug adapter launches one with "image".
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "dice/output/image_file.h"
#include "imgshade/image_shade.h"
#include "viewer/dap_server.h"
#include "viewer/debug_session.h"
#include "viewer/image_engine.h"
#include "viewer/scene_engine.h"

using namespace buffy::viewer;

namespace {

const std::string kShaders = std::string(BUFFY_IMAGE_SHADERS);
const std::string kClouds = kShaders + "/ref/clouds.png";  // 160 x 96
const std::string kPlate = kShaders + "/ref/plate.png";    // 160 x 96

class CollectSink : public slander::DiagnosticSink {
 public:
  void report(const slander::Diagnostic& d) override { text += slander::format_diagnostic(d); }
  std::string text;
};

// `buffy imgshade`'s output for the shader, inputs and parameters (channels R G B A ...).
struct Reference {
  int xres = 0, yres = 0, nch = 0;
  std::vector<float> pixels;
  const float* at(int x, int y) const { return &pixels[(std::size_t(y) * xres + x) * nch]; }
};
Reference imgshade_output(const std::string& shader, const ImageDebugOptions& o) {
  CollectSink sink;
  Reference ref;
  auto prog = imgshade::load_shader(shader, {}, sink);
  EXPECT_TRUE(prog) << sink.text;
  if (!prog) return ref;
  auto inst = std::make_shared<slander::ShaderInstance>(prog);
  for (const auto& [name, value] : o.params)
    EXPECT_TRUE(imgshade::set_param_text(*inst, name, value, nullptr));
  imgshade::Options opt;
  opt.inputs = imgshade::parse_inputs(o.inputs);
  opt.xres = o.xres;
  opt.yres = o.yres;
  opt.tile = o.tile;
  imgshade::ImageJob job(inst, opt, sink);
  EXPECT_TRUE(job.prepare()) << sink.text;
  EXPECT_TRUE(job.shade()) << sink.text;
  ref.xres = job.xres();
  ref.yres = job.yres();
  ref.nch = int(job.channels().size());
  ref.pixels = job.pixels();
  return ref;
}

struct ImageSession {
  std::vector<std::string> messages;
  DebugSession session;
  ImageSession(const std::string& shader, ImageDebugOptions o)
      : session(make_image_engine(std::move(o),
                                  [this](const std::string& m) { messages.push_back(m); }),
                [this](const std::string& m) { messages.push_back(m); }) {
    EXPECT_TRUE(session.open(shader)) << log();
    session.wait_render();
  }
  std::string log() const {
    std::string s;
    for (const auto& m : messages) s += m + "\n";
    return s;
  }
  // The grid and point whose raster position is pixel (x, y)'s centre.
  std::pair<int, int> point_of(int x, int y) {
    std::vector<GridValues> grids;
    std::string error;
    EXPECT_TRUE(session.read("P", grids, error)) << error;
    for (int g = 0; g < int(grids.size()); ++g)
      for (int i = 0; i < grids[g].npoints(); ++i)
        if (grids[g].raster[i * 2] == x + 0.5f && grids[g].raster[i * 2 + 1] == y + 0.5f)
          return {g, i};
    ADD_FAILURE() << "no point at pixel " << x << ", " << y;
    return {0, 0};
  }
};

ImageDebugOptions grade_options() {
  ImageDebugOptions o;
  o.inputs = {kClouds};
  o.params = {
      {"exposure", "0.3"}, {"saturation", "0.4"}, {"gain", "1.15,1,0.85"}, {"gamma", "1.2"}};
  return o;
}

// Every pixel of the run-to-the-end debugger's Ci equals imgshade's RGB.
void expect_ci_equals_output(const std::string& shader, const ImageDebugOptions& o,
                             const std::vector<std::pair<int, int>>& pixels) {
  const Reference ref = imgshade_output(shader, o);
  ASSERT_GT(ref.xres, 0);
  ImageSession s(shader, o);
  // The render is imgshade's output too.
  RenderFrame frame;
  s.session.update_frame(frame);
  ASSERT_EQ(frame.width, ref.xres);
  ASSERT_EQ(frame.height, ref.yres);
  EXPECT_TRUE(frame.done);
  for (int y = 0; y < ref.yres; ++y)
    for (int x = 0; x < ref.xres; ++x)
      for (int c = 0; c < 4; ++c)
        ASSERT_EQ(frame.rgba[(std::size_t(y) * ref.xres + x) * 4 + c], ref.at(x, y)[c])
            << x << "," << y;
  const auto [px, py] = pixels.front();
  ASSERT_TRUE(s.session.pick(px, py)) << s.log();
  EXPECT_EQ(s.session.selected()->name, "image");
  EXPECT_EQ(s.session.grid_count(),
            ((ref.xres + o.tile - 1) / o.tile) * ((ref.yres + o.tile - 1) / o.tile));
  ASSERT_TRUE(s.session.continue_()) << s.log();
  EXPECT_EQ(s.session.stop_reason(), StopReason::Finished);
  std::vector<GridValues> ci;
  std::string error;
  ASSERT_TRUE(s.session.read("Ci", ci, error)) << error;
  for (const auto& [x, y] : pixels) {
    const auto [g, i] = s.point_of(x, y);
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(ci[g].value(i, c), ref.at(x, y)[c],
                  1e-6f * std::max(1.0f, std::abs(ref.at(x, y)[c])))
          << "pixel " << x << "," << y << " channel " << c;
  }
  // And every other pixel of every tile, through the grids' raster positions.
  int checked = 0;
  for (const GridValues& g : ci)
    for (int i = 0; i < g.npoints(); ++i) {
      const int x = int(g.raster[i * 2]), y = int(g.raster[i * 2 + 1]);
      for (int c = 0; c < 3; ++c)
        ASSERT_NEAR(g.value(i, c), ref.at(x, y)[c],
                    1e-6f * std::max(1.0f, std::abs(ref.at(x, y)[c])));
      ++checked;
    }
  EXPECT_EQ(checked, ref.xres * ref.yres);
}

}  // namespace

// grade (an imager); blur, whose filter width comes from the derivatives across the tile (the
// debugger's grids must be imgshade's tiles for the values to agree); chromakey over a second,
// named input with 16-pixel tiles (the texture binding reaches the debugger's lookups). One test:
// each process pays OpenImageIO's start-up once.
TEST(ViewerImage, ValuesAtTheEndAreImgshadesOutput) {
  {
    SCOPED_TRACE("grade");
    expect_ci_equals_output(kShaders + "/grade.sl", grade_options(),
                            {{10, 20}, {159, 95}, {0, 0}, {80, 50}});
  }
  {
    SCOPED_TRACE("blur");
    ImageDebugOptions o;
    o.inputs = {kClouds};
    o.params = {{"width", "9"}};
    expect_ci_equals_output(kShaders + "/blur.sl", o, {{31, 31}, {32, 32}, {100, 70}});
  }
  {
    SCOPED_TRACE("chromakey");
    ImageDebugOptions o;
    o.inputs = {kPlate, "bg=" + kClouds};
    o.params = {{"background", "bg"}};
    o.tile = 16;
    expect_ci_equals_output(kShaders + "/chromakey.sl", o, {{5, 5}, {150, 90}});
  }
}

// A breakpoint in grade's loop stops once per channel; the film strip of x at the line after
// the exposure holds each channel of the un-premultiplied input times 2^exposure.
TEST(ViewerImage, BreakpointsAndFilmstripOnGrade) {
  ImageDebugOptions o;
  o.inputs = {kClouds};
  o.params = {{"exposure", "1"}};
  ImageSession s(kShaders + "/grade.sl", o);
  ASSERT_TRUE(s.session.pick(40, 40)) << s.log();
  const int loop_line = 17;  // x = range != 0 ? ...: x is still comp(c, i) * 2^exposure
  s.session.set_breakpoint(loop_line);
  for (int hit = 0; hit < 3; ++hit) {
    ASSERT_TRUE(s.session.continue_()) << s.log();
    EXPECT_EQ(s.session.stop_reason(), StopReason::Breakpoint);
    EXPECT_EQ(s.session.location().line, loop_line);
  }
  ASSERT_TRUE(s.session.continue_());
  EXPECT_EQ(s.session.stop_reason(), StopReason::Finished);

  // The input's un-premultiplied channels, read from the file itself (not through the VM).
  dice::ImageData input;
  std::string read_error;
  ASSERT_TRUE(dice::read_image(kClouds, input, read_error)) << read_error;
  ASSERT_EQ(input.width, 160);
  ASSERT_GE(input.channels, 3);
  auto channel = [&](int x, int y, int c) {
    return input.pixels[(std::size_t(y) * input.width + x) * input.channels + c];
  };
  auto expect_x_is_channel = [&](const std::vector<GridValues>& grids, int c) {
    int checked = 0;
    for (const GridValues& g : grids)
      for (int i = 0; i < g.npoints(); ++i) {
        const int x = int(g.raster[i * 2]), y = int(g.raster[i * 2 + 1]);
        const float a = input.channels >= 4 ? channel(x, y, 3) : 1.0f;
        const float unpremultiplied = a > 0 ? channel(x, y, c) / a : channel(x, y, c);
        EXPECT_NEAR(g.value(i, 0), 2.0f * unpremultiplied, 1e-4f)
            << "channel " << c << " pixel " << x << "," << y;
        ++checked;
      }
    EXPECT_EQ(checked, 160 * 96);
  };

  // Time travel: the recorded stops of the three hits hold x of each channel.
  s.session.add_inspector("x");
  ASSERT_TRUE(s.session.run()) << s.log();  // hit 1 (x of channel 0), then 2, 3 and the end
  ASSERT_TRUE(s.session.continue_());
  ASSERT_TRUE(s.session.continue_());
  ASSERT_TRUE(s.session.history_back());
  ASSERT_TRUE(s.session.history_back());
  EXPECT_FALSE(s.session.history().live());
  EXPECT_EQ(s.session.location().line, loop_line);
  expect_x_is_channel(s.session.find_inspector("x")->grids, 0);
  ASSERT_TRUE(s.session.history_forward());
  expect_x_is_channel(s.session.find_inspector("x")->grids, 1);
  ASSERT_TRUE(s.session.continue_());  // back to the newest (live) stop: channel 2
  EXPECT_TRUE(s.session.history().live());
  expect_x_is_channel(s.session.find_inspector("x")->grids, 2);
  ASSERT_TRUE(s.session.make_filmstrip("x", loop_line)) << s.log();
  const auto& strip = s.session.filmstrip();
  ASSERT_TRUE(strip);
  ASSERT_EQ(strip->frames.size(), 3u);
  for (int c = 0; c < 3; ++c) {
    SCOPED_TRACE("film strip frame " + std::to_string(c + 1));
    expect_x_is_channel(strip->frames[std::size_t(c)].grids, c);
  }
  // The film strip re-ran and came back; a watch works at a stop in the loop.
  s.session.set_breakpoint(loop_line, "i == 2");
  ASSERT_TRUE(s.session.run()) << s.log();
  EXPECT_EQ(s.session.location().line, loop_line);
  Inspector& w = s.session.add_watch("x * 0.5");
  EXPECT_TRUE(w.error.empty()) << w.error;
  EXPECT_EQ(w.stats.points, std::size_t(160 * 96));
}

// Run to NaN / Inf and uninitialised reads on an image (a surface shader, no input): the fault is
// where the session test's shader makes it, at every pixel of the first tile.
TEST(ViewerImage, RunToFaultOnAnImage) {
  ImageDebugOptions o;
  o.xres = 64;
  o.yres = 32;
  ImageSession s(std::string(VIEWER_TEST_DATA) + "/dbg_nan.sl", o);
  ASSERT_TRUE(s.session.pick(3, 3)) << s.log();
  EXPECT_EQ(s.session.grid_count(), 2);
  ASSERT_TRUE(s.session.run_to_fault()) << s.log();
  EXPECT_EQ(s.session.stop_reason(), StopReason::Fault);
  ASSERT_TRUE(s.session.fault());
  const FaultInfo& f = *s.session.fault();
  EXPECT_EQ(f.line, 9);
  EXPECT_FALSE(f.nan);                         // d * big * big overflows: Inf
  EXPECT_EQ(f.points.size(), 32u * 32u);       // s - 0.5 is never 0 at a pixel centre of 64
  EXPECT_EQ(f.raster.size(), 2u * 64u * 32u);  // both tiles stopped at the same instruction
  ASSERT_FALSE(s.session.uninitialised_reads().empty());
  EXPECT_EQ(s.session.uninitialised_reads()[0].line, 8);
  EXPECT_EQ(s.session.uninitialised_reads()[0].variable, "w");
}

// Edit and recompile: the edited shader runs on the same tiles; a compile error is kept with its
// line.
TEST(ViewerImage, RecompileAnImageShader) {
  ImageDebugOptions o;
  o.inputs = {kClouds};
  ImageSession s(kShaders + "/grade.sl", o);
  ASSERT_TRUE(s.session.pick(100, 10)) << s.log();
  std::string text = s.session.source_text();
  const std::size_t at = text.find("pow(2, exposure)");
  ASSERT_NE(at, std::string::npos);
  EXPECT_FALSE(
      s.session.recompile(text.substr(0, at) + "pow(2, exposure) +" + text.substr(at + 16)));
  ASSERT_FALSE(s.session.compile_errors().empty());
  EXPECT_EQ(s.session.compile_errors()[0].line, 15);
  text.replace(at, 16, "(1 + 3 * pow(2, exposure))");  // x = 4 c at exposure 0
  ASSERT_TRUE(s.session.recompile(text)) << s.log();
  s.session.set_breakpoint(17);
  ASSERT_TRUE(s.session.run()) << s.log();
  std::vector<GridValues> x, c;
  std::string error;
  ASSERT_TRUE(s.session.read("x", x, error)) << error;
  ASSERT_TRUE(s.session.read("c", c, error)) << error;
  ASSERT_EQ(x.size(), 15u);
  for (std::size_t g = 0; g < x.size(); ++g)
    for (int i = 0; i < x[g].npoints(); ++i)
      ASSERT_FLOAT_EQ(x[g].value(i, 0), 4 * c[g].value(i, 0));
}

TEST(ViewerImage, BadRequestsAreReported) {
  {
    ImageDebugOptions o;
    o.inputs = {"/nonexistent/in.exr"};
    std::vector<std::string> messages;
    DebugSession session(make_image_engine(o, nullptr),
                         [&](const std::string& m) { messages.push_back(m); });
    EXPECT_FALSE(session.open(kShaders + "/grade.sl"));
    ASSERT_FALSE(messages.empty());
    EXPECT_NE(messages.front().find("in.exr: error: cannot find the input image"),
              std::string::npos)
        << messages.front();
  }
  {
    ImageDebugOptions o;
    o.xres = 8;
    o.yres = 8;
    o.params = {{"width", "x"}};
    std::vector<std::string> messages;
    DebugSession session(make_image_engine(o, nullptr),
                         [&](const std::string& m) { messages.push_back(m); });
    EXPECT_FALSE(session.open(kShaders + "/blur.sl"));
    ASSERT_FALSE(messages.empty());
    EXPECT_NE(messages.front().find(
                  "blur.sl: error: --param width: parameter 'width' (float) wants 1 number(s)"),
              std::string::npos)
        << messages.front();
  }
  {
    ImageDebugOptions o;
    o.xres = 100;
    o.yres = 100;
    o.tile = 1;  // 10000 one-pixel tiles
    std::vector<std::string> messages;
    DebugSession session(make_image_engine(o, nullptr),
                         [&](const std::string& m) { messages.push_back(m); });
    EXPECT_FALSE(session.open(kShaders + "/clouds.sl"));
    ASSERT_FALSE(messages.empty());
    EXPECT_NE(messages.front().find("the debugger takes at most"), std::string::npos)
        << messages.front();
  }
}

// The debug adapter: launch "image" with inputs, params and a pixel; at a breakpoint on grade's
// last line, the value of its right-hand side at the focus point is imgshade's output pixel.
TEST(ViewerImage, DapLaunchWithImage) {
  using nlohmann::json;
  DapServer server([](MessageSink sink) { return make_scene_engine(std::move(sink)); });
  int seq = 1;
  auto send = [&](const std::string& command, json args = json::object()) {
    return server.handle(
        {{"seq", seq++}, {"type", "request"}, {"command", command}, {"arguments", args}});
  };
  auto find = [](const std::vector<json>& msgs, const std::string& type,
                 const std::string& name) -> const json* {
    for (const json& m : msgs)
      if (m["type"] == type && m.value(type == "event" ? "event" : "command", "") == name)
        return &m;
    return nullptr;
  };
  const std::string shader = kShaders + "/grade.sl";
  const ImageDebugOptions o = grade_options();
  send("initialize", {{"linesStartAt1", true}});
  auto bad =
      send("launch", {{"image", shader}, {"inputs", {kClouds}}, {"params", {{"gamma", "x"}}}});
  ASSERT_TRUE(find(bad, "response", "launch"));
  EXPECT_FALSE((*find(bad, "response", "launch"))["success"]);
  auto launch =
      send("launch",
           {{"image", shader},
            {"inputs", {kClouds}},
            {"params",
             {{"exposure", 0.3}, {"saturation", 0.4}, {"gain", {1.15, 1, 0.85}}, {"gamma", "1.2"}}},
            {"pixel", {37, 61}}});
  const json* lr = find(launch, "response", "launch");
  ASSERT_TRUE(lr);
  ASSERT_TRUE((*lr)["success"]) << lr->dump();
  send("setBreakpoints", {{"source", {{"path", shader}}}, {"breakpoints", {{{"line", 22}}}}});
  auto done = send("configurationDone");
  const json* stopped = find(done, "event", "stopped");
  ASSERT_TRUE(stopped);
  EXPECT_EQ((*stopped)["body"]["reason"], "breakpoint");
  auto threads = send("threads");
  EXPECT_EQ((*find(threads, "response", "threads"))["body"]["threads"].size(), 15u);  // 5 x 3 tiles
  auto ev = send("evaluate", {{"expression", "a > 0 ? g * a : g"}, {"frameId", 0}});
  const json* er = find(ev, "response", "evaluate");
  ASSERT_TRUE(er);
  ASSERT_TRUE((*er)["success"]) << er->dump();
  const std::string text = (*er)["body"]["result"];
  float got[3] = {};
  ASSERT_EQ(std::sscanf(text.c_str(), "(%f, %f, %f)", &got[0], &got[1], &got[2]), 3) << text;
  const Reference ref = imgshade_output(shader, o);
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(got[c], ref.at(37, 61)[c], 2e-6f + 1e-5f * std::abs(ref.at(37, 61)[c])) << text;
  // Run to the end: the adapter reports the end.
  auto end = send("continue");
  EXPECT_TRUE(find(end, "event", "terminated"));
}
