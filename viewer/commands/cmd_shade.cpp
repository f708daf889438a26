// buffy shade SHADER.sl|.slc: runs one shader over an N×N grid (a u,v plane or a sphere) with
// default or given lights, like OSL's testshade, under the VM's debugger so it can stop at a
// line (--stop-at LINE[:HIT]) and write any variable as an image (--var NAME[:FILE]; scalars
// grey, vectors and colours RGB, float EXR keeps exact values) or print its statistics.
// Data flow: source --giles (in-process, when built)--> .slc --slander::load--> Program
//            --ShaderInstance(+--param)--> Execution over a ShadingGrid --> images / stats.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "command.h"
#include "dice/output/image_file.h"
#include "viewer/inspector_image.h"
#include "slander/debug.h"
#include "slander/program.h"
#include "slander/shading_engine.h"
#include "buffy/read_file.h"
#include "giles/compiler.h"

namespace buffy::cmd_shade {
namespace {

using slander::Global;

class StderrSink : public slander::DiagnosticSink {
 public:
  void report(const slander::Diagnostic& d) override {
    std::fputs(slander::format_diagnostic(d).c_str(), stderr);
  }
};

// Default light shaders, written directly in .slc (docs/bytecode.md).
const char* kAmbientLight = R"(SLC 1
light buffy_ambient
param uniform float intensity 0.1
param uniform color lightcolor 1 1 1
global varying color Cl
temp uniform color $c
.code
.main
mul $c lightcolor intensity
mov Cl $c
)";
const char* kDistantLight = R"(SLC 1
light buffy_distant
param uniform float intensity 1
param uniform color lightcolor 1 1 1
param uniform vector direction 0 0 1
global varying color Cl
temp uniform color $c
const uniform float $0 0
.code
.main
solar_cone direction $0 3
mul $c lightcolor intensity
mov Cl $c
)";
const char* kPointLight = R"(SLC 1
light buffy_point
param uniform float intensity 1
param uniform color lightcolor 1 1 1
param uniform point from 0 0 0
global varying vector L
global varying color Cl
temp varying float $d
temp varying color $c
.code
.main
illuminate from 5
dot $d L L
mul $c lightcolor intensity
div $c $c $d
mov Cl $c
)";

std::vector<float> parse_numbers(const std::string& s, bool* ok) {
  std::vector<float> out;
  std::string t = s;
  for (char& c : t)
    if (c == ',') c = ' ';
  std::istringstream in(t);
  std::string w;
  *ok = true;
  while (in >> w) {
    char* end = nullptr;
    float f = std::strtof(w.c_str(), &end);
    if (end != w.c_str() + w.size()) *ok = false;
    out.push_back(f);
  }
  if (out.empty()) *ok = false;
  return out;
}

// Fills an N×N grid: a plane facing the camera at z = 1 spanning [-0.5,0.5]², or a unit sphere
// at z = 3. u,v,s,t in [0,1]; current space = camera space (eye at the origin, looking down +z).
void make_geometry(slander::ShadingGrid& g, bool sphere) {
  int n = g.nu();
  float du = 1.0f / (n - 1), dv = 1.0f / (n - 1);
  const float pi = 3.14159265f;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      int k = j * n + i;
      float u = i * du, v = j * dv;
      Imath::V3f P, N, dpdu, dpdv;
      if (sphere) {
        float phi = u * 2 * pi, theta = v * pi;
        Imath::V3f d(std::cos(phi) * std::sin(theta), -std::cos(theta), std::sin(phi) * std::sin(theta));
        P = d + Imath::V3f(0, 0, 3);
        N = d;
        dpdu = Imath::V3f(-std::sin(phi) * std::sin(theta), 0, std::cos(phi) * std::sin(theta)) * (2 * pi);
        dpdv = Imath::V3f(std::cos(phi) * std::cos(theta), std::sin(theta), std::sin(phi) * std::cos(theta)) * pi;
      } else {
        P = Imath::V3f(u - 0.5f, 0.5f - v, 1.0f);
        N = Imath::V3f(0, 0, -1);
        dpdu = Imath::V3f(1, 0, 0);
        dpdv = Imath::V3f(0, -1, 0);
      }
      g.set(Global::P, k, P.x, P.y, P.z);
      g.set(Global::N, k, N.x, N.y, N.z);
      g.set(Global::Ng, k, N.x, N.y, N.z);
      g.set(Global::I, k, P.x, P.y, P.z);
      g.set(Global::dPdu, k, dpdu.x, dpdu.y, dpdu.z);
      g.set(Global::dPdv, k, dpdv.x, dpdv.y, dpdv.z);
      g.set(Global::u, k, u);
      g.set(Global::v, k, v);
      g.set(Global::s, k, u);
      g.set(Global::t, k, v);
      g.set(Global::du, k, du);
      g.set(Global::dv, k, dv);
    }
  g.fill(Global::E, 0, 0, 0);
  g.fill(Global::Cs, 1, 1, 1);
  g.fill(Global::Os, 1, 1, 1);
}

std::string read_file(const std::string& path, bool* ok) {
  std::string text;
  *ok = buffy::read_file(path, &text);
  return text;
}

bool write_image(const std::string& file, const slander::SymbolValues& v, int res) {
  int nc = v.type.ncomp() == 1 ? 1 : 3;
  std::vector<float> pix(static_cast<std::size_t>(res) * res * nc);
  for (int i = 0; i < res * res; ++i)
    for (int c = 0; c < nc; ++c) pix[static_cast<std::size_t>(i) * nc + c] = v.at(i, c);
  dice::ImageLayout layout;
  layout.width = layout.height = res;
  layout.channels = nc;
  std::string error;
  if (!dice::write_image(file, dice::image_format_for(file), layout, dice::PixelType::f32, pix.data(), error)) {
    std::fprintf(stderr, "buffy shade: cannot write '%s': %s\n", file.c_str(), error.c_str());
    return false;
  }
  return true;
}

struct Options {
  std::string shader;
  std::string geometry = "plane";
  int res = 64;
  std::vector<std::string> params, lights, vars;
  std::string stop_at;
  bool stats = false;
  std::vector<std::string> includes;
  std::string filmstrip;  // VAR@LINE
  std::string output;     // -o: the film strip PNG
};

// --filmstrip VAR@LINE -o strip.png: VAR's grid at each hit of LINE, side by side (the viewer's
// `inspect VAR --at LINE`), through one range over every frame.
int run_filmstrip(const Options& o, slander::Execution& ex, const slander::Program& prog) {
  const std::size_t at = o.filmstrip.rfind('@');
  int line = 0;
  if (at == std::string::npos || at == 0 || std::sscanf(o.filmstrip.c_str() + at + 1, "%d", &line) != 1 || line < 1) {
    std::fprintf(stderr, "buffy shade: --filmstrip wants VAR@LINE, got '%s'\n", o.filmstrip.c_str());
    return 1;
  }
  if (o.output.empty()) {
    std::fprintf(stderr, "buffy shade: --filmstrip needs -o FILE.png\n");
    return 1;
  }
  const std::string var = o.filmstrip.substr(0, at);
  ex.add_breakpoint(prog.files().empty() ? "" : prog.files()[0], line);
  std::vector<buffy::viewer::GridValues> frames;
  buffy::viewer::DisplayRange range{0, 0};
  bool first = true;
  for (int hit = 0; hit < 256; ++hit) {
    const slander::StopReason r = ex.run();
    if (r == slander::StopReason::Error) {
      for (const auto& e : ex.errors()) std::fputs(slander::format_diagnostic(e).c_str(), stderr);
      return 1;
    }
    if (r != slander::StopReason::Breakpoint) break;
    std::string symbol = ex.resolve(var);
    if (symbol.empty()) symbol = var;
    const auto v = ex.values(symbol);
    if (!v || v->type.base == slander::BaseType::String || (v->type.ncomp() != 1 && v->type.ncomp() != 3)) {
      std::fprintf(stderr, "buffy shade: no float or triple variable '%s' at line %d\n", var.c_str(), line);
      return 1;
    }
    buffy::viewer::GridValues g;
    g.nu = g.nv = o.res;
    g.channels = v->type.ncomp();
    const auto mask = ex.mask();
    g.active.assign(mask.begin(), mask.end());
    g.active.resize(std::size_t(g.npoints()), 0);
    for (int i = 0; i < g.npoints(); ++i)
      for (int c = 0; c < g.channels; ++c) {
        const float f = v->at(v->npoints == 1 ? 0 : i, c);
        g.data.push_back(f);
        if (!g.is_active(i) || !std::isfinite(f)) continue;
        range.lo = first ? f : std::min(range.lo, f);
        range.hi = first ? f : std::max(range.hi, f);
        first = false;
      }
    frames.push_back(std::move(g));
  }
  if (frames.empty()) {
    std::fprintf(stderr, "buffy shade: line %d was not reached\n", line);
    return 1;
  }
  if (range.hi <= range.lo) range = {range.lo - 0.5f, range.lo + 0.5f};
  std::vector<const buffy::viewer::GridValues*> ptrs;
  for (const auto& f : frames) ptrs.push_back(&f);
  std::string error;
  if (!buffy::viewer::save_image(buffy::viewer::strip_image(ptrs, range), o.output, error)) {
    std::fprintf(stderr, "buffy shade: %s\n", error.c_str());
    return 1;
  }
  std::printf("%s at line %d: %zu frames, range [%g, %g] -> %s\n", var.c_str(), line, frames.size(), range.lo,
              range.hi, o.output.c_str());
  return 0;
}

int run_shade(const Options& o) {
  StderrSink sink;
  if (o.res < 2 || o.res > 4096) {
    std::fprintf(stderr, "buffy shade: --res must be in 2..4096\n");
    return 1;
  }
  bool ok = false;
  std::string text = read_file(o.shader, &ok);
  if (!ok) {
    std::fprintf(stderr, "buffy shade: cannot read '%s'\n", o.shader.c_str());
    return 1;
  }
  bool is_sl = o.shader.size() > 3 && o.shader.compare(o.shader.size() - 3, 3, ".sl") == 0;
  if (is_sl) {
    giles::Options gopt;
    gopt.include_paths = o.includes;
    giles::Compiler comp(gopt);
    giles::Result r = comp.compile(o.shader);
    if (!r.ok) {
      std::fputs(r.diagnostics_text().c_str(), stderr);
      return 1;
    }
    text = r.slc;
  }
  auto prog = slander::load_slc_text(text, o.shader, sink);
  if (!prog) return 1;
  slander::ShaderInstance inst(prog);
  for (const auto& p : o.params) {
    auto eq = p.find('=');
    if (eq == std::string::npos) {
      std::fprintf(stderr, "buffy shade: --param wants NAME=VALUE, got '%s'\n", p.c_str());
      return 1;
    }
    std::string name = p.substr(0, eq), val = p.substr(eq + 1);
    int s = prog->find_symbol(name);
    if (s < 0 || prog->symbols()[s].kind != slander::SymKind::Param) {
      std::fprintf(stderr, "buffy shade: shader '%s' has no parameter '%s'\n", prog->name().c_str(), name.c_str());
      return 1;
    }
    const auto& sy = prog->symbols()[s];
    slander::ParamValue pv;
    pv.name = name;
    pv.type = sy.type;
    if (sy.type.base == slander::BaseType::String) {
      pv.strings.assign(sy.type.elements(), val);
    } else {
      bool nok = false;
      pv.floats = parse_numbers(val, &nok);
      std::size_t want = static_cast<std::size_t>(sy.type.ncomp()) * sy.type.elements();
      if (nok && pv.floats.size() == 1 && want > 1) pv.floats.assign(want, pv.floats[0]);
      if (!nok || pv.floats.size() != want) {
        std::fprintf(stderr, "buffy shade: --param %s wants %zu number(s)\n", name.c_str(), want);
        return 1;
      }
    }
    inst.set_param(pv);
  }
  // lights
  std::vector<std::unique_ptr<slander::ShaderInstance>> light_insts;
  slander::CollectingSink light_sink;
  auto ambient = slander::load_slc_text(kAmbientLight, "<ambient light>", light_sink);
  auto distant = slander::load_slc_text(kDistantLight, "<distant light>", light_sink);
  auto point = slander::load_slc_text(kPointLight, "<point light>", light_sink);
  std::vector<std::string> lights = o.lights;
  if (lights.empty()) lights = {"ambient:0.1", "distant:0.3,-0.4,1:1"};
  for (const auto& l : lights) {
    std::string kind = l.substr(0, l.find(':'));
    std::vector<std::string> parts;
    std::stringstream ls(l);
    std::string part;
    while (std::getline(ls, part, ':')) parts.push_back(part);
    bool nok = true;
    if (kind == "ambient") {
      auto li = std::make_unique<slander::ShaderInstance>(ambient);
      if (parts.size() > 1) li->set_param(slander::ParamValue::of_float("intensity", parse_numbers(parts[1], &nok)[0]));
      light_insts.push_back(std::move(li));
    } else if (kind == "distant" || kind == "point") {
      auto li = std::make_unique<slander::ShaderInstance>(kind == "distant" ? distant : point);
      if (parts.size() > 1) {
        auto v = parse_numbers(parts[1], &nok);
        if (v.size() != 3) nok = false;
        else li->set_param(slander::ParamValue::of_triple(kind == "distant" ? "direction" : "from",
                                                          kind == "distant" ? slander::BaseType::Vector : slander::BaseType::Point, v[0], v[1], v[2]));
      }
      if (nok && parts.size() > 2) li->set_param(slander::ParamValue::of_float("intensity", parse_numbers(parts[2], &nok)[0]));
      light_insts.push_back(std::move(li));
    } else {
      nok = false;
    }
    if (!nok) {
      std::fprintf(stderr, "buffy shade: bad --light '%s' (ambient[:I] | distant[:X,Y,Z[:I]] | point[:X,Y,Z[:I]])\n", l.c_str());
      return 1;
    }
  }
  slander::ShaderGroup group;
  for (auto& l : light_insts) group.lights.push_back(l.get());
  slander::ShadingGrid grid(o.res, o.res);
  make_geometry(grid, o.geometry == "sphere");
  grid.id = 1;
  slander::ShadingEngine engine(nullptr, &sink);
  engine.set_instruction_budget(200'000'000);
  slander::Execution ex(engine, grid, inst, &group);
  if (!o.filmstrip.empty()) return run_filmstrip(o, ex, *prog);
  if (!o.stop_at.empty()) {
    int line = 0, hit = 0;
    if (std::sscanf(o.stop_at.c_str(), "%d:%d", &line, &hit) < 1 || line < 1) {
      std::fprintf(stderr, "buffy shade: --stop-at wants LINE[:HIT]\n");
      return 1;
    }
    std::string file = prog->files().empty() ? "" : prog->files()[0];
    ex.add_breakpoint(file, line, hit);
  }
  slander::StopReason r = ex.run();
  if (r == slander::StopReason::Error) {
    for (const auto& e : ex.errors()) std::fputs(slander::format_diagnostic(e).c_str(), stderr);
    return 1;
  }
  if (!o.stop_at.empty()) {
    if (r != slander::StopReason::Breakpoint) {
      std::fprintf(stderr, "buffy shade: line %s was not reached\n", o.stop_at.c_str());
      return 1;
    }
    std::printf("stopped at %s (%d active points)\n", ex.location_text().c_str(), ex.active_count());
  }
  int status = 0;
  std::vector<std::string> names;
  for (const auto& v : o.vars) {
    std::string name = v.substr(0, v.find(':'));
    std::string file = v.find(':') == std::string::npos ? name + ".exr" : v.substr(v.find(':') + 1);
    auto vals = ex.values(name);
    if (!vals || vals->type.base == slander::BaseType::String) {
      std::fprintf(stderr, "buffy shade: no numeric variable '%s' in shader '%s'\n", name.c_str(), prog->name().c_str());
      status = 1;
      continue;
    }
    names.push_back(name);
    if (!write_image(file, *vals, o.res)) status = 1;
  }
  if (o.stats) {
    if (names.empty())
      for (const auto& s : prog->symbols())
        if (s.kind != slander::SymKind::Temp && s.kind != slander::SymKind::Const && s.type.base != slander::BaseType::String)
          names.push_back(s.name);
    for (const auto& n : names) {
      auto st = ex.stats(n);
      if (!st) continue;
      std::printf("%s: min %g max %g mean %g stddev %g", n.c_str(), st->min, st->max, st->mean, st->stddev);
      if (st->nan || st->inf) std::printf(" nan %d inf %d", st->nan, st->inf);
      std::printf("\n");
    }
  }
  return status;
}

buffy::CommandRegistration reg{"shade", "Run one shader over a plane or sphere and write variables as images",
                               [](CLI::App& sub) {
  auto o = std::make_shared<Options>();
  sub.add_option("shader", o->shader, "shader source (.sl) or compiled shader (.slc)")->required();
  sub.add_option("--geometry", o->geometry, "plane or sphere")->check(CLI::IsMember({"plane", "sphere"}));
  sub.add_option("--res", o->res, "grid resolution N (N×N points)");
  sub.add_option("--param", o->params, "NAME=VALUE (numbers separated by commas for triples)");
  sub.add_option("--light", o->lights, "ambient[:I] | distant[:X,Y,Z[:I]] | point[:X,Y,Z[:I]] (replaces the defaults)");
  sub.add_option("--var", o->vars, "NAME[:FILE] write a variable as an image (default NAME.exr)");
  sub.add_option("--stop-at", o->stop_at, "LINE[:HIT] stop before LINE runs for the HIT-th time");
  sub.add_flag("--stats", o->stats, "print min/max/mean/stddev of each variable");
  sub.add_option("--filmstrip", o->filmstrip, "VAR@LINE: VAR at each hit of LINE side by side, written to -o (PNG)");
  sub.add_option("-o", o->output, "output image of --filmstrip");
  sub.add_option("-I", o->includes, "include path for .sl sources");
  return std::function<int()>([o] { return run_shade(*o); });
}};

}  // namespace
}  // namespace buffy::cmd_shade
