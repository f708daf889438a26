// The RenderMan C API for procedural plug-ins (include/ri.h). A call made inside a plug-in's
// Subdivide is turned into the RiTarget call of its request: the token/value list is typed
// (inline declarations, RiDeclare, the standard tokens) and its values counted from the
// call's own topology arguments (as many as the storage class needs, RISpec §5), the request
// is written as RIB by RibWriter and parsed at once into the session's parser, whose target is
// the procedural's SceneBuilder. So every check of a RIB file applies, and an error costs the
// one call. Calls outside a session are reported and ignored.
#include <algorithm>
#include <array>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>
#include <sstream>
#include <vector>

#include "ri_session.h"
#include "ribparse/rib_writer.h"

namespace dice::detail {

using ribparse::Declaration;
using ribparse::ParamList;
using ribparse::ParamType;
using ribparse::StorageClass;

CProcedural::~CProcedural() {
  if (free && data) free(data);
}

namespace {

// Registered plug-in procedurals (nested RiProcedural with the plug-in's own function).
std::mutex registry_mu;
std::map<std::string, std::shared_ptr<CProcedural>, std::less<>> registry;
unsigned long long registry_next = 0;

// How many items each storage class has for one call.
struct Counts {
  size_t uniform = 1, varying = 1, vertex = 1, facevarying = 1;
  static Counts all(size_t n) { return {1, n, n, n}; }
};

}  // namespace

struct RiSession::State {
  ribparse::Parser& parser;
  ribparse::DiagnosticSink& sink;
  std::shared_ptr<CProcedural> plugin;
  State* outer = nullptr;
  std::ostringstream text;
  ribparse::RibWriter writer{text};
  std::map<std::string, Declaration, std::less<>> declared;
  int ncomps = 3, ustep = 3, vstep = 3;
  std::vector<std::string> registered;  // ids to drop when the session ends

  State(ribparse::Parser& p, ribparse::DiagnosticSink& s, std::shared_ptr<CProcedural> pl)
      : parser(p), sink(s), plugin(std::move(pl)) {}

  std::string file() const { return plugin ? plugin->name : std::string("<ri>"); }

  void error(std::string_view call, const std::string& message) {
    ribparse::Diagnostic d;
    d.severity = ribparse::Severity::Error;
    d.code = ribparse::ErrorCode::Consistency;
    d.loc.file = ribparse::intern_file_name(file());
    d.message = std::string(call) + ": " + message;
    sink.report(d);
  }

  // Parses the request just written.
  void emit() {
    writer.flush();
    std::string rib = text.str();
    text.str(std::string());
    parser.parse_string(rib, file());
  }

  // Types a token/value list and copies the values the counts call for.
  bool params(std::string_view call, RtInt n, RtToken tokens[], RtPointer parms[], const Counts& c,
              ParamList& out) {
    out.clear();
    if (n < 0 || (n > 0 && (!tokens || !parms))) {
      error(call, "bad token/value list");
      return false;
    }
    for (RtInt i = 0; i < n; ++i) {
      if (!tokens[i]) break;
      std::string_view token = tokens[i];
      Declaration d;
      std::string name, err;
      bool inline_decl = token.find_first_of(" \t") != std::string_view::npos;
      if (inline_decl) {
        if (!ribparse::parse_declaration(token, &d, &name, &err)) {
          error(call, "bad inline declaration \"" + std::string(token) + "\": " + err);
          return false;
        }
      } else {
        name = std::string(token);
        auto it = declared.find(name);
        if (it != declared.end())
          d = it->second;
        else if (!ribparse::standard_declaration(name, &d)) {
          error(call, "undeclared token \"" + name + "\" (declare it with RiDeclare or inline)");
          return false;
        }
      }
      if (!parms[i]) {
        error(call, "token \"" + name + "\" has no value");
        return false;
      }
      size_t items = 1;
      switch (d.storage) {
        case StorageClass::Constant:
          items = 1;
          break;
        case StorageClass::Uniform:
          items = c.uniform;
          break;
        case StorageClass::Varying:
          items = c.varying;
          break;
        case StorageClass::Vertex:
          items = c.vertex;
          break;
        case StorageClass::FaceVarying:
        case StorageClass::FaceVertex:
          items = c.facevarying;
          break;
      }
      int comps = ribparse::type_components(d.type, ncomps);
      size_t count = items * size_t(comps) * size_t(d.array_size);
      ribparse::Param& p = out.add();
      p.name = name;
      p.storage = d.storage;
      p.type = d.type;
      p.array_size = d.array_size;
      p.components = comps;
      p.inline_declared = inline_decl;
      p.floats.clear();
      p.ints.clear();
      p.strings.clear();
      if (d.type == ParamType::String) {
        auto* v = static_cast<RtString*>(parms[i]);
        for (size_t k = 0; k < count; ++k) p.strings.emplace_back(v[k] ? v[k] : "");
      } else if (d.type == ParamType::Integer || d.type == ParamType::Bool) {
        auto* v = static_cast<RtInt*>(parms[i]);
        p.ints.assign(v, v + count);
      } else {
        auto* v = static_cast<RtFloat*>(parms[i]);
        p.floats.assign(v, v + count);
      }
    }
    return true;
  }
};

namespace {
thread_local RiSession::State* current = nullptr;
}  // namespace

RiSession::RiSession(ribparse::Parser& parser, ribparse::DiagnosticSink& sink,
                     std::shared_ptr<CProcedural> plugin)
    : state_(std::make_unique<State>(parser, sink, std::move(plugin))) {
  state_->outer = current;
  current = state_.get();
}

RiSession::~RiSession() {
  current = state_->outer;
  std::lock_guard<std::mutex> lock(registry_mu);
  for (const std::string& id : state_->registered) registry.erase(id);
}

std::shared_ptr<CProcedural> find_c_procedural(std::string_view id) {
  std::lock_guard<std::mutex> lock(registry_mu);
  auto it = registry.find(id);
  return it == registry.end() ? nullptr : it->second;
}

}  // namespace dice::detail

using dice::detail::Counts;
using dice::detail::current;
using ribparse::ParamList;

namespace {

const ribparse::SourceLoc kLoc{};

// The session of this thread, or null after reporting the call as outside one.
dice::detail::RiSession::State* session(const char* call) {
  if (!current) std::fprintf(stderr, "error: %s called outside a procedural's Subdivide\n", call);
  return current;
}

// Collects a varargs token/value list (ended by RI_NULL).
struct VarList {
  std::vector<RtToken> tokens;
  std::vector<RtPointer> values;
  RtInt n() const { return RtInt(tokens.size()); }
  RtToken* t() { return tokens.data(); }
  RtPointer* v() { return values.data(); }
};
void collect(va_list ap, VarList& l) {
  for (int i = 0; i < 100000; ++i) {
    RtToken t = va_arg(ap, RtToken);
    if (!t) break;
    l.tokens.push_back(t);
    l.values.push_back(va_arg(ap, RtPointer));
  }
}
// The varargs form RiX(fixed arguments, token, value, ..., RI_NULL) of a request with a
// parameter list: collects the pairs and calls RiXV. `params`/`args` are parenthesised lists
// (the fixed parameters as declared, their names); `last` is the last fixed parameter.
#define RI_UNPAREN(...) __VA_ARGS__
#define RI_VARARGS_FORM(Name, params, args, last)  \
  RtVoid Name(RI_UNPAREN params, ...) {            \
    VarList l;                                     \
    va_list ap;                                    \
    va_start(ap, last);                            \
    collect(ap, l);                                \
    va_end(ap);                                    \
    Name##V(RI_UNPAREN args, l.n(), l.t(), l.v()); \
  }

std::span<const int> ints(const RtInt* p, RtInt n) {
  return p && n > 0 ? std::span<const int>(p, size_t(n)) : std::span<const int>();
}
std::span<const float> floats(const RtFloat* p, size_t n) {
  return p && n > 0 ? std::span<const float>(p, n) : std::span<const float>();
}
size_t sum(const RtInt* p, RtInt n) {
  size_t s = 0;
  for (RtInt i = 0; p && i < n; ++i) s += p[i] > 0 ? size_t(p[i]) : 0;
  return s;
}
// Number of points indexed: the largest index + 1.
size_t points_of(const RtInt* verts, size_t n) {
  size_t m = 0;
  for (size_t i = 0; verts && i < n; ++i)
    if (verts[i] >= 0) m = std::max(m, size_t(verts[i]) + 1);
  return m;
}
ribparse::Matrix matrix(RtMatrix m) {
  ribparse::Matrix r;
  for (int i = 0; i < 16; ++i) r[size_t(i)] = m[i / 4][i % 4];
  return r;
}
// Segments and varying values along one direction of a patch mesh or curve (false: the
// topology is bad; the parser would reject it, and the value counts are unknown).
bool segments(bool cubic, bool periodic, int k, int step, size_t* varying, size_t* segs) {
  size_t s;
  if (!cubic) {
    if (k < (periodic ? 1 : 2)) return false;
    s = size_t(periodic ? k : k - 1);
  } else if (periodic) {
    if (k < 1 || step < 1 || k % step != 0) return false;
    s = size_t(k / step);
  } else {
    if (k < 4 || step < 1 || (k - 4) % step != 0) return false;
    s = size_t((k - 4) / step + 1);
  }
  *segs = s;
  *varying = periodic ? s : s + 1;
  return true;
}

#define RI_SESSION(call)   \
  auto* s = session(call); \
  if (!s) return;          \
  ParamList pl;

// A request with a parameter list: types it, writes it, parses it.
#define RI_WITH_PARAMS(call, counts, write)                     \
  do {                                                          \
    if (!s->params(call, n, tokens, parms, counts, pl)) return; \
    s->writer.write;                                            \
    s->emit();                                                  \
  } while (0)
#define RI_PLAIN(call, write) \
  do {                        \
    auto* s = session(call);  \
    if (!s) return;           \
    s->writer.write;          \
    s->emit();                \
  } while (0)

}  // namespace

extern "C" {

RtToken RI_P = const_cast<char*>("P"), RI_PZ = const_cast<char*>("Pz"),
        RI_PW = const_cast<char*>("Pw"), RI_N = const_cast<char*>("N"),
        RI_NP = const_cast<char*>("Np"), RI_CS = const_cast<char*>("Cs"),
        RI_OS = const_cast<char*>("Os"), RI_S = const_cast<char*>("s"),
        RI_T = const_cast<char*>("t"), RI_ST = const_cast<char*>("st");
RtToken RI_WIDTH = const_cast<char*>("width"),
        RI_CONSTANTWIDTH = const_cast<char*>("constantwidth");
RtToken RI_BILINEAR = const_cast<char*>("bilinear"), RI_BICUBIC = const_cast<char*>("bicubic"),
        RI_LINEAR = const_cast<char*>("linear"), RI_CUBIC = const_cast<char*>("cubic");
RtToken RI_PERIODIC = const_cast<char*>("periodic"),
        RI_NONPERIODIC = const_cast<char*>("nonperiodic");
RtToken RI_INSIDE = const_cast<char*>("inside"), RI_OUTSIDE = const_cast<char*>("outside"),
        RI_LH = const_cast<char*>("lh"), RI_RH = const_cast<char*>("rh");
RtToken RI_KA = const_cast<char*>("Ka"), RI_KD = const_cast<char*>("Kd"),
        RI_KS = const_cast<char*>("Ks"), RI_ROUGHNESS = const_cast<char*>("roughness"),
        RI_SPECULARCOLOR = const_cast<char*>("specularcolor");
RtBasis RiBezierBasis = {{-1, 3, -3, 1}, {3, -6, 3, 0}, {-3, 3, 0, 0}, {1, 0, 0, 0}};
RtBasis RiBSplineBasis = {{-1.f / 6, 3.f / 6, -3.f / 6, 1.f / 6},
                          {3.f / 6, -6.f / 6, 3.f / 6, 0},
                          {-3.f / 6, 0, 3.f / 6, 0},
                          {1.f / 6, 4.f / 6, 1.f / 6, 0}};
RtBasis RiCatmullRomBasis = {
    {-0.5f, 1.5f, -1.5f, 0.5f}, {1, -2.5f, 2, -0.5f}, {-0.5f, 0, 0.5f, 0}, {0, 1, 0, 0}};
RtBasis RiHermiteBasis = {{2, 1, -2, 1}, {-3, -2, 3, -1}, {0, 1, 0, 0}, {1, 0, 0, 0}};
RtBasis RiPowerBasis = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};

// ---- declarations and blocks ----
RtToken RiDeclare(char* name, char* declaration) {
  auto* s = session("RiDeclare");
  if (!s || !name || !declaration) return name;
  ribparse::Declaration d;
  std::string err;
  if (!ribparse::parse_declaration(declaration, &d, nullptr, &err)) {
    s->error("RiDeclare", "bad declaration \"" + std::string(declaration) + "\": " + err);
    return name;
  }
  s->declared[name] = d;
  s->writer.declare(kLoc, name, declaration, d);
  s->emit();
  return name;
}
RtVoid RiAttributeBegin(void) {
  RI_PLAIN("RiAttributeBegin", attribute_begin(kLoc));
}
RtVoid RiAttributeEnd(void) {
  RI_PLAIN("RiAttributeEnd", attribute_end(kLoc));
}
RtVoid RiTransformBegin(void) {
  RI_PLAIN("RiTransformBegin", transform_begin(kLoc));
}
RtVoid RiTransformEnd(void) {
  RI_PLAIN("RiTransformEnd", transform_end(kLoc));
}

// ---- attributes ----
RtVoid RiColor(RtColor c) {
  auto* s = session("RiColor");
  if (!s || !c) return;
  s->writer.color(kLoc, floats(c, size_t(s->ncomps)));
  s->emit();
}
RtVoid RiOpacity(RtColor c) {
  auto* s = session("RiOpacity");
  if (!s || !c) return;
  s->writer.opacity(kLoc, floats(c, size_t(s->ncomps)));
  s->emit();
}
RtVoid RiTextureCoordinates(RtFloat s1, RtFloat t1, RtFloat s2, RtFloat t2, RtFloat s3, RtFloat t3,
                            RtFloat s4, RtFloat t4) {
  RI_PLAIN("RiTextureCoordinates",
           texture_coordinates(kLoc, std::array<float, 8>{s1, t1, s2, t2, s3, t3, s4, t4}));
}
RtVoid RiSurfaceV(RtToken name, RtInt n, RtToken tokens[], RtPointer parms[]) {
  RI_SESSION("RiSurface");
  RI_WITH_PARAMS("RiSurface", Counts{}, surface(kLoc, name ? name : "", pl));
}
RI_VARARGS_FORM(RiSurface, (RtToken name), (name), name)
RtVoid RiDisplacementV(RtToken name, RtInt n, RtToken tokens[], RtPointer parms[]) {
  RI_SESSION("RiDisplacement");
  RI_WITH_PARAMS("RiDisplacement", Counts{}, displacement(kLoc, name ? name : "", pl));
}
RI_VARARGS_FORM(RiDisplacement, (RtToken name), (name), name)
RtVoid RiAttributeV(RtToken name, RtInt n, RtToken tokens[], RtPointer parms[]) {
  RI_SESSION("RiAttribute");
  RI_WITH_PARAMS("RiAttribute", Counts{}, attribute(kLoc, name ? name : "", pl));
}
RI_VARARGS_FORM(RiAttribute, (RtToken name), (name), name)
RtVoid RiShadingRate(RtFloat size) {
  RI_PLAIN("RiShadingRate", shading_rate(kLoc, size));
}
RtVoid RiShadingInterpolation(RtToken type) {
  RI_PLAIN("RiShadingInterpolation", shading_interpolation(kLoc, type ? type : ""));
}
RtVoid RiMatte(RtBoolean onoff) {
  RI_PLAIN("RiMatte", matte(kLoc, onoff != 0));
}
RtVoid RiBound(RtBound b) {
  if (!b) return;
  RI_PLAIN("RiBound", bound(kLoc, ribparse::Bound{b[0], b[1], b[2], b[3], b[4], b[5]}));
}
RtVoid RiOrientation(RtToken o) {
  RI_PLAIN("RiOrientation", orientation(kLoc, o ? o : ""));
}
RtVoid RiReverseOrientation(void) {
  RI_PLAIN("RiReverseOrientation", reverse_orientation(kLoc));
}
RtVoid RiSides(RtInt sides) {
  RI_PLAIN("RiSides", sides(kLoc, sides));
}
RtVoid RiBasis(RtBasis ubasis, RtInt ustep, RtBasis vbasis, RtInt vstep) {
  auto* s = session("RiBasis");
  if (!s || !ubasis || !vbasis) return;
  ribparse::Basis u, v;
  u.m = matrix(ubasis);
  v.m = matrix(vbasis);
  if (ustep >= 1 && ustep <= 4 && vstep >= 1 && vstep <= 4) {
    s->ustep = ustep;
    s->vstep = vstep;
  }
  s->writer.basis(kLoc, u, ustep, v, vstep);
  s->emit();
}

// ---- transformations ----
RtVoid RiIdentity(void) {
  RI_PLAIN("RiIdentity", identity(kLoc));
}
RtVoid RiTransform(RtMatrix m) {
  if (!m) return;
  RI_PLAIN("RiTransform", transform(kLoc, matrix(m)));
}
RtVoid RiConcatTransform(RtMatrix m) {
  if (!m) return;
  RI_PLAIN("RiConcatTransform", concat_transform(kLoc, matrix(m)));
}
RtVoid RiTranslate(RtFloat dx, RtFloat dy, RtFloat dz) {
  RI_PLAIN("RiTranslate", translate(kLoc, dx, dy, dz));
}
RtVoid RiRotate(RtFloat angle, RtFloat dx, RtFloat dy, RtFloat dz) {
  RI_PLAIN("RiRotate", rotate(kLoc, angle, dx, dy, dz));
}
RtVoid RiScale(RtFloat sx, RtFloat sy, RtFloat sz) {
  RI_PLAIN("RiScale", scale(kLoc, sx, sy, sz));
}
RtVoid RiSkew(RtFloat angle, RtFloat dx1, RtFloat dy1, RtFloat dz1, RtFloat dx2, RtFloat dy2,
              RtFloat dz2) {
  RI_PLAIN("RiSkew", skew(kLoc, angle, dx1, dy1, dz1, dx2, dy2, dz2));
}
RtVoid RiCoordinateSystem(RtToken space) {
  RI_PLAIN("RiCoordinateSystem", coordinate_system(kLoc, space ? space : ""));
}

// ---- primitives ----
RtVoid RiPolygonV(RtInt nverts, RtInt n, RtToken tokens[], RtPointer parms[]) {
  RI_SESSION("RiPolygon");
  RI_WITH_PARAMS("RiPolygon", Counts::all(size_t(std::max(nverts, 0))), polygon(kLoc, nverts, pl));
}
RI_VARARGS_FORM(RiPolygon, (RtInt nverts), (nverts), nverts)
RtVoid RiGeneralPolygonV(RtInt nloops, RtInt nverts[], RtInt n, RtToken tokens[],
                         RtPointer parms[]) {
  RI_SESSION("RiGeneralPolygon");
  RI_WITH_PARAMS("RiGeneralPolygon", Counts::all(sum(nverts, nloops)),
                 general_polygon(kLoc, ints(nverts, nloops), pl));
}
RI_VARARGS_FORM(RiGeneralPolygon, (RtInt nloops, RtInt nverts[]), (nloops, nverts), nverts)
RtVoid RiPointsPolygonsV(RtInt npolys, RtInt nverts[], RtInt verts[], RtInt n, RtToken tokens[],
                         RtPointer parms[]) {
  RI_SESSION("RiPointsPolygons");
  size_t corners = sum(nverts, npolys), npts = points_of(verts, corners);
  Counts c{size_t(std::max(npolys, 0)), npts, npts, corners};
  RI_WITH_PARAMS("RiPointsPolygons", c,
                 points_polygons(kLoc, ints(nverts, npolys), ints(verts, RtInt(corners)), pl));
}
RI_VARARGS_FORM(RiPointsPolygons, (RtInt npolys, RtInt nverts[], RtInt verts[]),
                (npolys, nverts, verts), verts)
RtVoid RiPointsGeneralPolygonsV(RtInt npolys, RtInt nloops[], RtInt nverts[], RtInt verts[],
                                RtInt n, RtToken tokens[], RtPointer parms[]) {
  RI_SESSION("RiPointsGeneralPolygons");
  size_t loops = sum(nloops, npolys), corners = sum(nverts, RtInt(loops));
  size_t npts = points_of(verts, corners);
  Counts c{size_t(std::max(npolys, 0)), npts, npts, corners};
  RI_WITH_PARAMS("RiPointsGeneralPolygons", c,
                 points_general_polygons(kLoc, ints(nloops, npolys), ints(nverts, RtInt(loops)),
                                         ints(verts, RtInt(corners)), pl));
}
RI_VARARGS_FORM(RiPointsGeneralPolygons,
                (RtInt npolys, RtInt nloops[], RtInt nverts[], RtInt verts[]),
                (npolys, nloops, nverts, verts), verts)
RtVoid RiPatchV(RtToken type, RtInt n, RtToken tokens[], RtPointer parms[]) {
  RI_SESSION("RiPatch");
  std::string_view t = type ? type : "";
  Counts c{1, 4, t == "bicubic" ? 16u : 4u, 4};
  RI_WITH_PARAMS("RiPatch", c, patch(kLoc, t, pl));
}
RI_VARARGS_FORM(RiPatch, (RtToken type), (type), type)
RtVoid RiPatchMeshV(RtToken type, RtInt nu, RtToken uwrap, RtInt nv, RtToken vwrap, RtInt n,
                    RtToken tokens[], RtPointer parms[]) {
  RI_SESSION("RiPatchMesh");
  std::string_view t = type ? type : "", uw = uwrap ? uwrap : "", vw = vwrap ? vwrap : "";
  bool cubic = t == "bicubic";
  size_t uvar, useg, vvar, vseg;
  if (!segments(cubic, uw == "periodic", nu, s->ustep, &uvar, &useg) ||
      !segments(cubic, vw == "periodic", nv, s->vstep, &vvar, &vseg)) {
    s->error("RiPatchMesh", "nu/nv do not fit the patch type, wrap modes and basis steps");
    return;
  }
  Counts c{useg * vseg, uvar * vvar, size_t(nu) * size_t(nv), uvar * vvar};
  RI_WITH_PARAMS("RiPatchMesh", c, patch_mesh(kLoc, t, nu, uw, nv, vw, pl));
}
RI_VARARGS_FORM(RiPatchMesh, (RtToken type, RtInt nu, RtToken uwrap, RtInt nv, RtToken vwrap),
                (type, nu, uwrap, nv, vwrap), vwrap)
RtVoid RiNuPatchV(RtInt nu, RtInt uorder, RtFloat uknot[], RtFloat umin, RtFloat umax, RtInt nv,
                  RtInt vorder, RtFloat vknot[], RtFloat vmin, RtFloat vmax, RtInt n,
                  RtToken tokens[], RtPointer parms[]) {
  RI_SESSION("RiNuPatch");
  if (nu < 1 || nv < 1 || uorder < 1 || vorder < 1 || nu < uorder || nv < vorder) {
    s->error("RiNuPatch", "needs order >= 1 and n >= order in both directions");
    return;
  }
  size_t useg = size_t(1 + nu - uorder), vseg = size_t(1 + nv - vorder);
  Counts c{useg * vseg, (useg + 1) * (vseg + 1), size_t(nu) * size_t(nv), (useg + 1) * (vseg + 1)};
  RI_WITH_PARAMS("RiNuPatch", c,
                 nu_patch(kLoc, nu, uorder, floats(uknot, size_t(nu + uorder)), umin, umax, nv,
                          vorder, floats(vknot, size_t(nv + vorder)), vmin, vmax, pl));
}
RI_VARARGS_FORM(RiNuPatch,
                (RtInt nu, RtInt uorder, RtFloat uknot[], RtFloat umin, RtFloat umax, RtInt nv,
                 RtInt vorder, RtFloat vknot[], RtFloat vmin, RtFloat vmax),
                (nu, uorder, uknot, umin, umax, nv, vorder, vknot, vmin, vmax), vmax)
RtVoid RiSubdivisionMeshV(RtToken scheme, RtInt nfaces, RtInt nverts[], RtInt verts[], RtInt ntags,
                          RtToken tags[], RtInt nargs[], RtInt intargs[], RtFloat floatargs[],
                          RtInt n, RtToken tokens[], RtPointer parms[]) {
  RI_SESSION("RiSubdivisionMesh");
  size_t corners = sum(nverts, nfaces), npts = points_of(verts, corners);
  std::vector<std::string> tag_list;
  size_t nint = 0, nflt = 0;
  for (RtInt i = 0; tags && nargs && i < ntags; ++i) {
    tag_list.emplace_back(tags[i] ? tags[i] : "");
    nint += size_t(std::max(nargs[2 * i], 0));
    nflt += size_t(std::max(nargs[2 * i + 1], 0));
  }
  Counts c{size_t(std::max(nfaces, 0)), npts, npts, corners};
  RI_WITH_PARAMS("RiSubdivisionMesh", c,
                 subdivision_mesh(kLoc, scheme ? scheme : "", ints(nverts, nfaces),
                                  ints(verts, RtInt(corners)), tag_list,
                                  ints(nargs, 2 * RtInt(tag_list.size())),
                                  ints(intargs, RtInt(nint)), floats(floatargs, nflt), pl));
}
RI_VARARGS_FORM(RiSubdivisionMesh,
                (RtToken scheme, RtInt nfaces, RtInt nverts[], RtInt verts[], RtInt ntags,
                 RtToken tags[], RtInt nargs[], RtInt intargs[], RtFloat floatargs[]),
                (scheme, nfaces, nverts, verts, ntags, tags, nargs, intargs, floatargs), floatargs)
// The quadrics whose arguments are all floats (RI_QUADRIC: Name, RibWriter method, the
// arguments, the last one); 4 values per storage class.
#define RI_QUADRIC(Name, method, params, args, last)                                    \
  RtVoid Ri##Name##V(RI_UNPAREN params, RtInt n, RtToken tokens[], RtPointer parms[]) { \
    RI_SESSION("Ri" #Name);                                                             \
    RI_WITH_PARAMS("Ri" #Name, Counts::all(4), method(kLoc, RI_UNPAREN args, pl));      \
  }                                                                                     \
  RI_VARARGS_FORM(Ri##Name, params, args, last)
RI_QUADRIC(Sphere, sphere, (RtFloat radius, RtFloat zmin, RtFloat zmax, RtFloat thetamax),
           (radius, zmin, zmax, thetamax), thetamax)
RI_QUADRIC(Cone, cone, (RtFloat height, RtFloat radius, RtFloat thetamax),
           (height, radius, thetamax), thetamax)
RI_QUADRIC(Cylinder, cylinder, (RtFloat radius, RtFloat zmin, RtFloat zmax, RtFloat thetamax),
           (radius, zmin, zmax, thetamax), thetamax)
RI_QUADRIC(Paraboloid, paraboloid, (RtFloat rmax, RtFloat zmin, RtFloat zmax, RtFloat thetamax),
           (rmax, zmin, zmax, thetamax), thetamax)
RI_QUADRIC(Disk, disk, (RtFloat height, RtFloat radius, RtFloat thetamax),
           (height, radius, thetamax), thetamax)
RI_QUADRIC(Torus, torus,
           (RtFloat majorradius, RtFloat minorradius, RtFloat phimin, RtFloat phimax,
            RtFloat thetamax),
           (majorradius, minorradius, phimin, phimax, thetamax), thetamax)
#undef RI_QUADRIC
RtVoid RiHyperboloidV(RtPoint point1, RtPoint point2, RtFloat thetamax, RtInt n, RtToken tokens[],
                      RtPointer parms[]) {
  RI_SESSION("RiHyperboloid");
  if (!point1 || !point2) return;
  std::array<float, 3> p1{point1[0], point1[1], point1[2]}, p2{point2[0], point2[1], point2[2]};
  RI_WITH_PARAMS("RiHyperboloid", Counts::all(4), hyperboloid(kLoc, p1, p2, thetamax, pl));
}
RI_VARARGS_FORM(RiHyperboloid, (RtPoint point1, RtPoint point2, RtFloat thetamax),
                (point1, point2, thetamax), thetamax)
RtVoid RiPointsV(RtInt npoints, RtInt n, RtToken tokens[], RtPointer parms[]) {
  RI_SESSION("RiPoints");
  RI_WITH_PARAMS("RiPoints", Counts::all(size_t(std::max(npoints, 0))), points(kLoc, npoints, pl));
}
RI_VARARGS_FORM(RiPoints, (RtInt npoints), (npoints), npoints)
RtVoid RiCurvesV(RtToken type, RtInt ncurves, RtInt nvertices[], RtToken wrap, RtInt n,
                 RtToken tokens[], RtPointer parms[]) {
  RI_SESSION("RiCurves");
  std::string_view t = type ? type : "", w = wrap ? wrap : "";
  size_t vertex = 0, varying = 0;
  for (RtInt i = 0; nvertices && i < ncurves; ++i) {
    size_t var, segs;
    if (!segments(t == "cubic", w == "periodic", nvertices[i], s->vstep, &var, &segs)) {
      s->error("RiCurves", "curve " + std::to_string(i) + " has a bad vertex count");
      return;
    }
    vertex += size_t(nvertices[i]);
    varying += var;
  }
  Counts c{size_t(std::max(ncurves, 0)), varying, vertex, varying};
  RI_WITH_PARAMS("RiCurves", c, curves(kLoc, t, ints(nvertices, ncurves), w, pl));
}
RI_VARARGS_FORM(RiCurves, (RtToken type, RtInt ncurves, RtInt nvertices[], RtToken wrap),
                (type, ncurves, nvertices, wrap), wrap)

// ---- procedurals ----
RtVoid RiProcDelayedReadArchive(RtPointer, RtFloat) {
  if (auto* s = session("RiProcDelayedReadArchive"))
    s->error("RiProcDelayedReadArchive", "pass it to RiProcedural instead of calling it");
}
RtVoid RiProcRunProgram(RtPointer, RtFloat) {
  if (auto* s = session("RiProcRunProgram"))
    s->error("RiProcRunProgram", "pass it to RiProcedural instead of calling it");
}
RtVoid RiProcDynamicLoad(RtPointer, RtFloat) {
  if (auto* s = session("RiProcDynamicLoad"))
    s->error("RiProcDynamicLoad", "pass it to RiProcedural instead of calling it");
}
RtVoid RiProcFree(RtPointer data) {
  std::free(data);
}

RtVoid RiProcedural(RtPointer data, RtBound b, RtProcSubdivFunc subdivfunc,
                    RtProcFreeFunc freefunc) {
  auto* s = session("RiProcedural");
  if (!s) return;
  if (!b || !subdivfunc) {
    s->error("RiProcedural", "needs a bound and a subdivide function");
    return;
  }
  ribparse::Bound bound{b[0], b[1], b[2], b[3], b[4], b[5]};
  std::vector<std::string> args;
  const char* name = "DynamicLoad";
  int nstrings = 0;
  if (subdivfunc == RiProcDelayedReadArchive)
    name = "DelayedReadArchive", nstrings = 1;
  else if (subdivfunc == RiProcRunProgram)
    name = "RunProgram", nstrings = 2;
  else if (subdivfunc == RiProcDynamicLoad)
    nstrings = 2;
  if (nstrings) {
    auto* strings = static_cast<RtString*>(data);
    for (int i = 0; i < nstrings; ++i) args.emplace_back(strings && strings[i] ? strings[i] : "");
    if (freefunc) freefunc(data);  // the strings are copied
  } else {
    // The plug-in's own function: registered, and named by its id in the RIB.
    auto proc = std::make_shared<dice::detail::CProcedural>();
    proc->library = s->plugin ? s->plugin->library : nullptr;
    proc->name = s->file();
    proc->data = data;
    proc->subdivide = subdivfunc;
    proc->free = freefunc;
    std::string id;
    {
      std::lock_guard<std::mutex> lock(dice::detail::registry_mu);
      id = std::to_string(++dice::detail::registry_next);
      dice::detail::registry[id] = proc;
    }
    s->registered.push_back(id);
    args = {std::string(dice::detail::kCProceduralPrefix) + id, ""};
  }
  s->writer.procedural(kLoc, name, args, bound);
  s->emit();
}

}  // extern "C"
