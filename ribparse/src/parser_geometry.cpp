// Handlers of the geometric primitives. Each checks its topology (counts, wrap modes, orders,
// knot vectors, index ranges), derives how many values each storage class needs
// (RISpec §5: constant 1, uniform per face/patch/curve, varying per corner, vertex per control
// point, facevarying per face corner) and validates every parameter against it.
#include <algorithm>
#include <cmath>

#include "parser_impl.h"

namespace ribparse {

using namespace detail;

namespace {

// Number of items of the position parameter (P, Pw or Pz), or -1 when absent; -2 on a
// malformed count (reported by the caller).
long long position_count(const ParamList& params, bool allow_pz, const Param** which) {
  for (const char* name : {"P", "Pw", "Pz"}) {
    if (!allow_pz && name[1] == 'z') continue;
    const Param* p = params.peek(name);
    if (!p) continue;
    *which = p;
    size_t per = size_t(p->components) * size_t(p->array_size);
    if (per == 0 || p->value_count() % per != 0) return -2;
    return (long long)(p->value_count() / per);
  }
  return -1;
}

}  // namespace

// Shared by the point-based primitives: finds P (or Pw/Pz) and its item count.
static bool find_positions(Parser::Impl& im, bool allow_pz, size_t* n) {
  const Param* which = nullptr;
  long long c = position_count(im.params, allow_pz, &which);
  if (c == -1) {
    im.error_req(allow_pz ? "needs \"P\", \"Pw\" or \"Pz\"" : "needs \"P\" or \"Pw\"",
                 ErrorCode::MissingData);
    return false;
  }
  if (c == -2) {
    im.error_req("\"" + which->name + "\" holds " + std::to_string(which->value_count()) +
                     " values, not a multiple of " +
                     std::to_string(which->components * which->array_size),
                 ErrorCode::Consistency);
    return false;
  }
  *n = size_t(c);
  return true;
}

// "bilinear" or "bicubic" (Patch, PatchMesh).
static bool patch_type(Parser::Impl& im, const std::string& type, bool* cubic) {
  if (type == "bilinear") *cubic = false;
  else if (type == "bicubic") *cubic = true;
  else {
    im.error_req("unknown patch type \"" + type.substr(0, 80) + "\" (bilinear or bicubic)",
                 ErrorCode::BadToken);
    return false;
  }
  return true;
}

// A mesh's positions (PatchMesh, NuPatch): P (or Pw/Pz) with nu x nv items.
static bool find_mesh_positions(Parser::Impl& im, bool allow_pz, int nu, int nv) {
  size_t n;
  if (!find_positions(im, allow_pz, &n)) return false;
  const size_t expected = size_t(nu) * size_t(nv);
  if (n != expected) {
    im.error_req("nu x nv = " + std::to_string(expected) + " control points, but \"P\" has " +
                     std::to_string(n),
                 ErrorCode::Consistency);
    return false;
  }
  return true;
}

bool Parser::Impl::check_Polygon(const SourceLoc&, int& nvertices, ParamList&) {
  size_t n;
  if (!find_positions(*this, false, &n)) return false;
  if (n < 3) {
    error_req("a polygon needs at least 3 vertices, found " + std::to_string(n),
              ErrorCode::Consistency);
    return false;
  }
  ClassCounts c;
  c.varying = c.vertex = c.facevarying = c.facevertex = n;
  if (!validate_counts(c)) return false;
  nvertices = int(n);
  return true;
}

bool Parser::Impl::check_GeneralPolygon(const SourceLoc&, std::vector<int>& nverts, ParamList&) {
  if (nverts.empty()) {
    error_req("needs at least one loop", ErrorCode::Consistency);
    return false;
  }
  size_t total = 0;
  for (int v : nverts) {
    if (v < 3) {
      error_req("every loop needs at least 3 vertices", ErrorCode::Consistency);
      return false;
    }
    total += size_t(v);
  }
  size_t n;
  if (!find_positions(*this, false, &n)) return false;
  if (n != total) {
    error_req("the loops have " + std::to_string(total) + " vertices but \"P\" has " +
                  std::to_string(n) + " points",
              ErrorCode::Consistency);
    return false;
  }
  ClassCounts c;
  c.varying = c.vertex = c.facevarying = c.facevertex = n;
  if (!validate_counts(c)) return false;
  return true;
}

// Checks vertex indices against the point count; returns max index + 1 via *needed.
static bool check_indices(Parser::Impl& im, std::span<const int> verts, size_t npoints,
                          const char* what) {
  for (size_t i = 0; i < verts.size(); ++i) {
    if (verts[i] < 0 || size_t(verts[i]) >= npoints) {
      im.error_req(std::string(what) + " index " + std::to_string(verts[i]) + " (entry " +
                       std::to_string(i) + ") is out of range: \"P\" has " +
                       std::to_string(npoints) + " points",
                   ErrorCode::Range);
      return false;
    }
  }
  return true;
}

// Sums `counts`, each at least `min_each` (else "every ITEM needs ..."), and checks the sum
// against the length of the array the counts index into. Reports and returns false on failure.
static bool check_count_sum(Parser::Impl& im, const std::vector<int>& counts, int min_each,
                            const char* item, const char* counts_name, size_t expected,
                            const char* indexed_name, const char* indexed_unit) {
  size_t total = 0;
  for (int v : counts) {
    if (v < min_each || v < 0) {
      im.error_req(min_each <= 0 ? std::string("every ") + item + " needs a count >= 0, found " +
                                       std::to_string(v)
                   : min_each == 1 ? std::string("every ") + item + " needs at least one loop"
                                 : std::string("every ") + item + " needs at least " +
                                       std::to_string(min_each) + " vertices, found " +
                                       std::to_string(v),
                   ErrorCode::Consistency);
      return false;
    }
    total += size_t(v);
  }
  if (total != expected) {
    im.error_req(std::string(counts_name) + " adds up to " + std::to_string(total) + " but " +
                     indexed_name + " holds " + std::to_string(expected) + " " + indexed_unit,
                 ErrorCode::Consistency);
    return false;
  }
  return true;
}

bool Parser::Impl::check_PointsPolygons(const SourceLoc&, std::vector<int>& nverts,
                                        std::vector<int>& verts, ParamList&) {
  if (!check_count_sum(*this, nverts, 3, "polygon", "nvertices", verts.size(), "vertices",
                       "indices"))
    return false;
  size_t n;
  if (!find_positions(*this, false, &n) || !check_indices(*this, verts, n, "vertex")) return false;
  ClassCounts c;
  c.uniform = nverts.size();
  c.varying = c.vertex = n;
  c.facevarying = c.facevertex = verts.size();
  if (!validate_counts(c)) return false;
  return true;
}

bool Parser::Impl::check_PointsGeneralPolygons(const SourceLoc&, std::vector<int>& nloops,
                                               std::vector<int>& nverts, std::vector<int>& verts,
                                               ParamList&) {
  if (!check_count_sum(*this, nloops, 1, "polygon", "nloops", nverts.size(), "nvertices",
                       "loops") ||
      !check_count_sum(*this, nverts, 0, "loop", "nvertices", verts.size(), "vertices",
                       "indices"))
    return false;
  size_t n;
  if (!find_positions(*this, false, &n) || !check_indices(*this, verts, n, "vertex")) return false;
  ClassCounts c;
  c.uniform = nloops.size();
  c.varying = c.vertex = n;
  c.facevarying = c.facevertex = verts.size();
  if (!validate_counts(c)) return false;
  if (!drop_degenerate_loops()) return false;
  return true;
}

// PointsGeneralPolygons loops of fewer than 3 vertices (exporters write them for collapsed
// holes): a hole is skipped, a polygon whose outer loop is degenerate is skipped whole, with
// a warning each; the uniform and facevarying values of what is skipped go with it. False
// (after a warning) when nothing is left.
bool Parser::Impl::drop_degenerate_loops() {
  std::vector<int>& nloops = ints[0];
  std::vector<int>& nverts = ints[1];
  std::vector<int>& verts = ints[2];
  bool any = false;
  for (int v : nverts) any = any || v < 3;
  if (!any) return true;
  std::vector<char> keep_poly(nloops.size(), 1);
  std::vector<char> keep_corner(verts.size(), 1);
  std::vector<int> new_loops, new_nverts, new_verts;
  size_t loop = 0, corner = 0;
  for (size_t poly = 0; poly < nloops.size(); ++poly) {
    bool outer_bad = nverts[loop] < 3;
    if (outer_bad) {
      warn_req("polygon " + std::to_string(poly) + " has an outer loop of " +
               std::to_string(nverts[loop]) + (nverts[loop] == 1 ? " vertex" : " vertices") +
               ", the polygon is skipped");
      keep_poly[poly] = 0;
    }
    int kept = 0;
    for (int l = 0; l < nloops[poly]; ++l, ++loop) {
      int nv = nverts[loop];
      bool keep = !outer_bad && nv >= 3;
      if (!outer_bad && nv < 3)
        warn_req("loop " + std::to_string(l) + " of polygon " + std::to_string(poly) + " has " +
                 std::to_string(nv) + (nv == 1 ? " vertex" : " vertices") +
                 ", the loop is skipped");
      for (int k = 0; k < nv; ++k, ++corner) {
        keep_corner[corner] = keep;
        if (keep) new_verts.push_back(verts[corner]);
      }
      if (keep) {
        new_nverts.push_back(nv);
        ++kept;
      }
    }
    if (kept) new_loops.push_back(kept);
  }
  if (new_loops.empty()) {
    warn_req("no polygon is left, the request is skipped");
    return false;
  }
  auto filter = [](auto& values, const std::vector<char>& keep, size_t per) {
    size_t out = 0;
    for (size_t i = 0; i < keep.size(); ++i)
      if (keep[i]) {
        for (size_t k = 0; k < per; ++k) values[out * per + k] = values[i * per + k];
        ++out;
      }
    values.resize(out * per);
  };
  for (size_t i = 0; i < params.size(); ++i) {
    Param& p = params[i];
    const std::vector<char>* keep = nullptr;
    if (p.storage == StorageClass::Uniform) keep = &keep_poly;
    else if (p.storage == StorageClass::FaceVarying || p.storage == StorageClass::FaceVertex)
      keep = &keep_corner;
    if (!keep || p.inferred_type) continue;
    size_t per = size_t(p.components) * size_t(p.array_size);
    if (!p.floats.empty()) filter(p.floats, *keep, per);
    if (!p.ints.empty()) filter(p.ints, *keep, per);
    if (!p.strings.empty()) filter(p.strings, *keep, per);
  }
  nloops = std::move(new_loops);
  nverts = std::move(new_nverts);
  verts = std::move(new_verts);
  return true;
}

bool Parser::Impl::check_Patch(const SourceLoc&, std::string& type, ParamList&) {
  bool cubic;
  if (!patch_type(*this, type, &cubic)) return false;
  const size_t need = cubic ? 16 : 4;
  size_t n;
  if (!find_positions(*this, true, &n)) return false;
  if (n != need) {
    error_req("a " + type + " patch needs " + std::to_string(need) + " control points, found " +
                  std::to_string(n),
              ErrorCode::Consistency);
    return false;
  }
  ClassCounts c;
  c.varying = c.facevarying = c.facevertex = 4;
  c.vertex = need;
  if (!validate_counts(c)) return false;
  return true;
}

bool Parser::Impl::check_PatchMesh(const SourceLoc&, std::string& type, int& nu, std::string& uwrap,
                                   int& nv, std::string& vwrap, ParamList&) {
  bool cubic;
  if (!patch_type(*this, type, &cubic)) return false;
  bool periodic[2];
  std::string* wraps[2] = {&uwrap, &vwrap};
  for (int i = 0; i < 2; ++i) {
    if (*wraps[i] == "wrap" || *wraps[i] == "nowrap") {
      // Older exporters' spelling (Aqsis rejects it, Pixie and PRMan accept it).
      std::string meant = *wraps[i] == "wrap" ? "periodic" : "nonperiodic";
      warn_req("wrap mode \"" + *wraps[i] + "\" read as \"" + meant + "\"");
      *wraps[i] = meant;
    }
    if (*wraps[i] == "periodic") periodic[i] = true;
    else if (*wraps[i] == "nonperiodic") periodic[i] = false;
    else {
      error_req("unknown wrap mode \"" + wraps[i]->substr(0, 80) + "\" (periodic or nonperiodic)",
                ErrorCode::BadToken);
      return false;
    }
  }
  // Patches and varying values along each direction.
  size_t patches[2], varying[2];
  int counts[2] = {nu, nv};
  int steps[2] = {attr.ustep, attr.vstep};
  for (int i = 0; i < 2; ++i) {
    const char* dir = i == 0 ? "nu" : "nv";
    int k = counts[i];
    if (!cubic) {
      if (k < (periodic[i] ? 1 : 2)) {
        error_req(std::string(dir) + " = " + std::to_string(k) + " is too small", ErrorCode::Range);
        return false;
      }
      patches[i] = size_t(periodic[i] ? k : k - 1);
    } else if (periodic[i]) {
      if (k < 1 || k % steps[i] != 0) {
        error_req(std::string(dir) + " = " + std::to_string(k) +
                      " does not fit a periodic bicubic mesh with step " + std::to_string(steps[i]),
                  ErrorCode::Range);
        return false;
      }
      patches[i] = size_t(k / steps[i]);
    } else {
      if (k < 4 || (k - 4) % steps[i] != 0) {
        error_req(std::string(dir) + " = " + std::to_string(k) +
                      " does not fit a bicubic mesh with step " + std::to_string(steps[i]) +
                      " (needs 4 + a multiple of the step)",
                  ErrorCode::Range);
        return false;
      }
      patches[i] = size_t((k - 4) / steps[i] + 1);
    }
    varying[i] = periodic[i] ? patches[i] : patches[i] + 1;
  }
  if (!find_mesh_positions(*this, true, nu, nv)) return false;
  const size_t expected = size_t(nu) * size_t(nv);
  ClassCounts c;
  c.uniform = patches[0] * patches[1];
  c.varying = c.facevarying = c.facevertex = varying[0] * varying[1];
  c.vertex = expected;
  if (!validate_counts(c)) return false;
  return true;
}

// Checks one direction of a NURBS: order, knot count, monotonic knots, parameter range.
static bool check_nurbs_dir(Parser::Impl& im, const char* dir, int n, int order,
                            const std::vector<float>& knots, float mn, float mx) {
  if (order < 1 || n < order) {
    im.error_req(std::string(dir) + ": needs order >= 1 and n >= order (n " + std::to_string(n) +
                     ", order " + std::to_string(order) + ")",
                 ErrorCode::Range);
    return false;
  }
  if (knots.size() != size_t(n) + size_t(order)) {
    im.error_req(std::string(dir) + ": expected " + std::to_string(size_t(n) + size_t(order)) +
                     " knots (n + order), found " + std::to_string(knots.size()),
                 ErrorCode::Consistency);
    return false;
  }
  for (size_t i = 1; i < knots.size(); ++i)
    if (knots[i] < knots[i - 1]) {
      im.error_req(std::string(dir) + ": knots decrease at entry " + std::to_string(i),
                   ErrorCode::Range);
      return false;
    }
  float lo = knots[size_t(order - 1)], hi = knots[size_t(n)];
  float eps = 1e-5f * std::max(1.f, std::max(std::fabs(lo), std::fabs(hi)));
  if (mn > mx || mn < lo - eps || mx > hi + eps) {
    im.error_req(std::string(dir) + ": parameter range [" + std::to_string(mn) + ", " +
                     std::to_string(mx) + "] is outside the knot range [" + std::to_string(lo) +
                     ", " + std::to_string(hi) + "]",
                 ErrorCode::Range);
    return false;
  }
  return true;
}

bool Parser::Impl::check_NuPatch(const SourceLoc&, int& nu, int& uorder, std::vector<float>& uknot,
                                 float& umin, float& umax, int& nv, int& vorder,
                                 std::vector<float>& vknot, float& vmin, float& vmax, ParamList&) {
  if (!check_nurbs_dir(*this, "u", nu, uorder, uknot, umin, umax) ||
      !check_nurbs_dir(*this, "v", nv, vorder, vknot, vmin, vmax))
    return false;
  if (!find_mesh_positions(*this, false, nu, nv)) return false;
  const size_t expected = size_t(nu) * size_t(nv);
  ClassCounts c;
  size_t useg = size_t(1 + nu - uorder), vseg = size_t(1 + nv - vorder);
  c.uniform = useg * vseg;
  c.varying = c.facevarying = c.facevertex = (useg + 1) * (vseg + 1);
  c.vertex = expected;
  if (!validate_counts(c)) return false;
  return true;
}

void Parser::Impl::handle_SubdivisionMesh() {
  std::string scheme;
  std::vector<int>& nverts = ints[0];
  std::vector<int>& verts = ints[1];
  std::vector<int>& nargs = ints[2];
  std::vector<int>& intargs = ints[3];
  std::vector<float>& floatargs = floats[0];
  std::vector<std::string>& tags = strings[0];
  std::vector<std::string>& stringargs = strings[1];
  tags.clear();
  nargs.clear();
  intargs.clear();
  floatargs.clear();
  stringargs.clear();
  if (!arg_string(&scheme, "scheme") || !arg_int_array(&nverts, "nvertices") ||
      !arg_int_array(&verts, "vertices"))
    return;
  // The tag arrays may be left out entirely (the parameter list follows at once).
  if (!at_request_end() && lex->peek().kind != TokKind::String) {
    if (!arg_string_array(&tags, "tags") || !arg_int_array(&nargs, "nargs") ||
        !arg_int_array(&intargs, "intargs") || !arg_float_array(&floatargs, "floatargs"))
      return;
    // A later form adds string arguments: a fourth array, and three counts per tag.
    Token& t = lex->peek();
    if (t.kind == TokKind::ArrayBegin && !arg_string_array(&stringargs, "stringargs")) return;
  }
  if (!read_params(ParamContext::Primitive)) return;
  if (scheme.empty()) {
    error_req("empty scheme name", ErrorCode::BadToken);
    return;
  }
  size_t total = 0;
  for (int v : nverts) {
    if (v < 3) {
      error_req("every face needs at least 3 vertices, found " + std::to_string(v),
                ErrorCode::Consistency);
      return;
    }
    total += size_t(v);
  }
  if (total != verts.size()) {
    error_req("nvertices adds up to " + std::to_string(total) + " but vertices holds " +
                  std::to_string(verts.size()) + " indices",
              ErrorCode::Consistency);
    return;
  }
  size_t n;
  if (!find_positions(*this, false, &n) || !check_indices(*this, verts, n, "vertex")) return;
  size_t per_tag = tags.empty() ? 2 : nargs.size() / tags.size();
  if ((per_tag != 2 && per_tag != 3) || nargs.size() != per_tag * tags.size()) {
    error_req("nargs must hold 2 (or 3) counts per tag: " + std::to_string(tags.size()) +
                  " tags, " + std::to_string(nargs.size()) + " counts",
              ErrorCode::Consistency);
    return;
  }
  size_t ni = 0, nf = 0, ns = 0;
  for (size_t i = 0; i < tags.size(); ++i) {
    int ci = nargs[per_tag * i], cf = nargs[per_tag * i + 1];
    int cs = per_tag == 3 ? nargs[per_tag * i + 2] : 0;
    if (ci < 0 || cf < 0 || cs < 0) {
      error_req("negative argument count for tag \"" + tags[i].substr(0, 80) + "\"",
                ErrorCode::Range);
      return;
    }
    if (ni + size_t(ci) > intargs.size() || nf + size_t(cf) > floatargs.size() ||
        ns + size_t(cs) > stringargs.size()) {
      error_req("tag \"" + tags[i].substr(0, 80) + "\" needs more arguments than given",
                ErrorCode::Consistency);
      return;
    }
    std::span<const int> args(intargs.data() + ni, size_t(ci));
    const std::string& tag = tags[i];
    if (tag == "hole") {
      for (int f : args)
        if (f < 0 || size_t(f) >= nverts.size()) {
          error_req("hole face " + std::to_string(f) + " is out of range (" +
                        std::to_string(nverts.size()) + " faces)",
                    ErrorCode::Range);
          return;
        }
    } else if (tag == "crease" || tag == "corner") {
      if (tag == "crease" && ci < 2) {
        error_req("a crease needs at least 2 vertices", ErrorCode::Consistency);
        return;
      }
      if (cf < 1) {
        error_req("tag \"" + tag + "\" needs a sharpness value", ErrorCode::Consistency);
        return;
      }
      if (!check_indices(*this, args, n, tag.c_str())) return;
    }
    ni += size_t(ci);
    nf += size_t(cf);
    ns += size_t(cs);
  }
  if (ni != intargs.size() || nf != floatargs.size() || ns != stringargs.size()) {
    error_req("nargs accounts for " + std::to_string(ni) + " integer and " + std::to_string(nf) +
                  " float arguments, but " + std::to_string(intargs.size()) + " and " +
                  std::to_string(floatargs.size()) + " are given",
              ErrorCode::Consistency);
    return;
  }
  std::vector<int> nargs2;  // the target sees two counts per tag
  std::span<const int> nargs_view = nargs;
  if (per_tag == 3) {
    for (size_t i = 0; i < tags.size(); ++i) {
      nargs2.push_back(nargs[3 * i]);
      nargs2.push_back(nargs[3 * i + 1]);
    }
    nargs_view = nargs2;
  }
  ClassCounts c;
  c.uniform = nverts.size();
  c.varying = c.vertex = n;
  c.facevarying = c.facevertex = verts.size();
  if (!validate_counts(c)) return;
  target.subdivision_mesh(req_loc, scheme, nverts, verts, tags, nargs_view, intargs, floatargs,
                          params);
}

bool Parser::Impl::quadric_params() {
  if (!read_params(ParamContext::Primitive)) return false;
  ClassCounts c;
  c.varying = c.vertex = c.facevarying = c.facevertex = 4;
  return validate_counts(c);
}

void Parser::Impl::handle_Hyperboloid() {
  float v[7];
  Token& t = lex->peek();
  if (t.kind == TokKind::ArrayBegin || t.kind == TokKind::FloatArray) {
    // Either one array of 7, or point1 [3] point2 [3] thetamax.
    std::vector<float>& a = floats[0];
    if (!arg_float_array(&a, "point1")) return;
    if (a.size() == 7) {
      std::copy(a.begin(), a.end(), v);
    } else if (a.size() == 3) {
      std::copy(a.begin(), a.end(), v);
      if (!arg_floats(v + 3, 3, "point2") || !arg_float(&v[6], "thetamax")) return;
    } else {
      error_req("expected point1 (3 values) or all 7 values, found " + std::to_string(a.size()),
                ErrorCode::Syntax);
      return;
    }
  } else if (!arg_floats(v, 7, "x1 y1 z1 x2 y2 z2 thetamax")) {
    return;
  }
  if (!quadric_params()) return;
  target.hyperboloid(req_loc, {v[0], v[1], v[2]}, {v[3], v[4], v[5]}, v[6], params);
}

bool Parser::Impl::check_Points(const SourceLoc&, int& npoints, ParamList&) {
  size_t n;
  if (!find_positions(*this, false, &n)) return false;
  if (n > size_t(std::numeric_limits<int>::max())) {
    error_req("too many points", ErrorCode::Limit);
    return false;
  }
  ClassCounts c;
  c.varying = c.vertex = c.facevarying = c.facevertex = n;
  if (!validate_counts(c)) return false;
  npoints = int(n);
  return true;
}

bool Parser::Impl::check_Curves(const SourceLoc&, std::string& type, std::vector<int>& nvertices,
                                std::string& wrap, ParamList&) {
  bool cubic;
  if (type == "linear") cubic = false;
  else if (type == "cubic") cubic = true;
  else {
    error_req("unknown curve type \"" + type.substr(0, 80) + "\" (linear or cubic)",
              ErrorCode::BadToken);
    return false;
  }
  bool periodic;
  if (wrap == "periodic") periodic = true;
  else if (wrap == "nonperiodic") periodic = false;
  else {
    error_req("unknown wrap mode \"" + wrap.substr(0, 80) + "\" (periodic or nonperiodic)",
              ErrorCode::BadToken);
    return false;
  }
  if (nvertices.empty()) {
    error_req("needs at least one curve", ErrorCode::Consistency);
    return false;
  }
  size_t vertex = 0, varying = 0;
  int step = attr.vstep;
  for (size_t i = 0; i < nvertices.size(); ++i) {
    int nv = nvertices[i];
    size_t segs;
    if (!cubic) {
      if (nv < 2) {
        error_req("curve " + std::to_string(i) + " needs at least 2 vertices, found " +
                      std::to_string(nv),
                  ErrorCode::Consistency);
        return false;
      }
      segs = size_t(periodic ? nv : nv - 1);
    } else if (periodic) {
      if (nv < 1 || nv % step != 0) {
        error_req("periodic cubic curve " + std::to_string(i) + " has " + std::to_string(nv) +
                      " vertices, not a multiple of the v step " + std::to_string(step),
                  ErrorCode::Consistency);
        return false;
      }
      segs = size_t(nv / step);
    } else {
      if (nv < 4 || (nv - 4) % step != 0) {
        error_req("cubic curve " + std::to_string(i) + " has " + std::to_string(nv) +
                      " vertices; needs 4 + a multiple of the v step " + std::to_string(step),
                  ErrorCode::Consistency);
        return false;
      }
      segs = size_t((nv - 4) / step + 1);
    }
    vertex += size_t(nv);
    varying += periodic ? segs : segs + 1;
  }
  size_t n;
  if (!find_positions(*this, false, &n)) return false;
  if (n != vertex) {
    error_req("nvertices adds up to " + std::to_string(vertex) + " but \"P\" has " +
                  std::to_string(n) + " points",
              ErrorCode::Consistency);
    return false;
  }
  ClassCounts c;
  c.uniform = nvertices.size();
  c.varying = c.facevarying = c.facevertex = varying;
  c.vertex = vertex;
  if (!validate_counts(c)) return false;
  return true;
}

bool Parser::Impl::check_Blobby(const SourceLoc&, int& nleaf, std::vector<int>& code,
                                std::vector<float>& flt, std::vector<std::string>& str,
                                ParamList&) {
  if (nleaf < 0) {
    error_req("nleaf must not be negative", ErrorCode::Range);
    return false;
  }
  // Walk the program: operands must exist, float/string indices must be in range, and
  // combiners may only refer to earlier instructions.
  size_t i = 0, instr = 0, leaves = 0;
  auto bad = [&](const std::string& why) {
    error_req("code entry " + std::to_string(i) + ": " + why, ErrorCode::Range);
  };
  auto operand = [&](int* out) -> bool {
    if (i >= code.size()) {
      bad("missing operand");
      return false;
    }
    *out = code[i++];
    return true;
  };
  auto float_block = [&](int index, size_t count) -> bool {
    if (index < 0 || size_t(index) + count > flt.size()) {
      bad("float index " + std::to_string(index) + " needs " + std::to_string(count) +
          " values, but floats holds " + std::to_string(flt.size()));
      return false;
    }
    return true;
  };
  auto earlier = [&](int ref) -> bool {
    if (ref < 0 || size_t(ref) >= instr) {
      bad("operand " + std::to_string(ref) + " does not name an earlier instruction");
      return false;
    }
    return true;
  };
  while (i < code.size()) {
    int op = code[i++];
    int a, b;
    switch (op) {
      case 1000:
        if (!operand(&a) || !float_block(a, 1)) return false;
        ++leaves;
        break;
      case 1001:
        if (!operand(&a) || !float_block(a, 16)) return false;
        ++leaves;
        break;
      case 1002:
        if (!operand(&a) || !float_block(a, 23)) return false;
        ++leaves;
        break;
      case 1003:
        if (!operand(&a) || !operand(&b)) return false;
        if (a < 0 || size_t(a) >= str.size()) {
          bad("string index " + std::to_string(a) + " is out of range");
          return false;
        }
        if (!float_block(b, 4)) return false;
        ++leaves;
        break;
      case 0:
      case 1:
      case 2:
      case 3: {
        if (!operand(&a)) return false;
        if (a < 0 || size_t(a) > code.size()) {
          bad("bad operand count " + std::to_string(a));
          return false;
        }
        for (int k = 0; k < a; ++k)
          if (!operand(&b) || !earlier(b)) return false;
        break;
      }
      case 4:
      case 5:
        if (!operand(&a) || !earlier(a) || !operand(&b) || !earlier(b)) return false;
        break;
      case 6:
      case 7:
        if (!operand(&a) || !earlier(a)) return false;
        break;
      default:
        bad("unknown opcode " + std::to_string(op));
        return false;
    }
    ++instr;
  }
  if (leaves != size_t(nleaf)) {
    error_req("nleaf is " + std::to_string(nleaf) + " but the code has " +
                  std::to_string(leaves) + " primitive fields",
              ErrorCode::Consistency);
    return false;
  }
  ClassCounts c;
  c.varying = c.vertex = c.facevarying = c.facevertex = size_t(nleaf);
  if (!validate_counts(c)) return false;
  return true;
}

bool Parser::Impl::check_Procedural(const SourceLoc&, std::string& name,
                                    std::vector<std::string>& args, std::array<float, 6>& b) {
  size_t need = 0;
  if (name == "DelayedReadArchive") need = 1;
  else if (name == "RunProgram" || name == "ReadProgram" || name == "DynamicLoad") need = 2;
  if (need && args.size() != need) {
    error_req("\"" + name + "\" takes " + std::to_string(need) + " arguments, found " +
                  std::to_string(args.size()),
              ErrorCode::Consistency);
    return false;
  }
  return true;
}

}  // namespace ribparse
