// Typed kernels of the plain (non-control, non-call) ops and the loader's choice among them.
// Component-wise ops treat a symbol as ncomp (x elements) arrays; a float operand of a triple or
// matrix op is broadcast by giving it component step 0. Each kernel is instantiated for the
// storage of its operands (uniform/varying) so that the inner loops are tight and vectorise.
#include <cstring>

#include "engine_ctx.h"
#include "kernel_util.h"
#include "kernels.h"
#include "lib/color_spaces.h"

namespace slander::detail {

namespace {

enum class Cls { F, T, M, S, Arr, Void };
Cls cls(const Symbol& s) {
  if (s.type.is_array()) return Cls::Arr;
  switch (s.type.base) {
    case BaseType::Float: return Cls::F;
    case BaseType::Matrix: return Cls::M;
    case BaseType::String: return Cls::S;
    case BaseType::Void: return Cls::Void;
    default: return Cls::T;
  }
}

// ---- component-wise unary / binary ----
struct OpMov { static float f(float a) { return a; } };
struct OpNeg { static float f(float a) { return -a; } };
struct OpNot { static float f(float a) { return a == 0.0f ? 1.0f : 0.0f; } };
struct OpAdd { static float f(float a, float b) { return a + b; } };
struct OpSub { static float f(float a, float b) { return a - b; } };
struct OpMul { static float f(float a, float b) { return a * b; } };
struct OpDiv { static float f(float a, float b) { return b != 0.0f ? a / b : 0.0f; } };
struct OpLt { static float f(float a, float b) { return a < b ? 1.0f : 0.0f; } };
struct OpLe { static float f(float a, float b) { return a <= b ? 1.0f : 0.0f; } };
struct OpGt { static float f(float a, float b) { return a > b ? 1.0f : 0.0f; } };
struct OpGe { static float f(float a, float b) { return a >= b ? 1.0f : 0.0f; } };
struct OpEq { static float f(float a, float b) { return a == b ? 1.0f : 0.0f; } };
struct OpNe { static float f(float a, float b) { return a != b ? 1.0f : 0.0f; } };
struct OpAnd { static float f(float a, float b) { return (a != 0.0f && b != 0.0f) ? 1.0f : 0.0f; } };
struct OpOr { static float f(float a, float b) { return (a != 0.0f || b != 0.0f) ? 1.0f : 0.0f; } };

constexpr int kScalarA = 0x100, kScalarB = 0x200;

template <class O, bool DV, bool AV>
void k_cw1(Exec& x, const Instruction& in) {
  int ds = in.args[0], as = in.args[1];
  int nc = in.aux & 0xff;
  float* d = x.d(ds);
  const float* a = x.d(as);
  int dc = x.cs(ds), ac = (in.aux & kScalarA) ? 0 : x.cs(as);
  for (int c = 0; c < nc; ++c) {
    if constexpr (DV) loop1<AV>(x, d + c * dc, a + c * ac, O::f);
    else d[c * dc] = O::f(a[c * ac]);
  }
}

template <class O, bool DV, bool AV, bool BV>
void k_cw2(Exec& x, const Instruction& in) {
  int ds = in.args[0], as = in.args[1], bs = in.args[2];
  int nc = in.aux & 0xff;
  float* d = x.d(ds);
  const float* a = x.d(as);
  const float* b = x.d(bs);
  int dc = x.cs(ds), ac = (in.aux & kScalarA) ? 0 : x.cs(as), bc = (in.aux & kScalarB) ? 0 : x.cs(bs);
  for (int c = 0; c < nc; ++c) {
    if constexpr (DV) loop2<AV, BV>(x, d + c * dc, a + c * ac, b + c * bc, O::f);
    else d[c * dc] = O::f(a[c * ac], b[c * bc]);
  }
  if constexpr (std::is_same_v<O, OpDiv>) {
    // count divisions by zero at active points
    int bcnt = BV ? x.n : 1;
    int zeros = 0;
    for (int c = 0; c < ((in.aux & kScalarB) ? 1 : nc); ++c)
      for (int i = 0; i < bcnt; ++i)
        if (b[c * bc + i] == 0.0f && (!BV || x.active(i))) ++zeros;
    if (zeros) x.faults[ds].div_zero += zeros;
  }
}

template <class O>
KernelFn pick1(bool dv, bool av) {
  if (!dv) return &k_cw1<O, false, false>;
  return av ? &k_cw1<O, true, true> : &k_cw1<O, true, false>;
}
template <class O>
KernelFn pick2(bool dv, bool av, bool bv) {
  if (!dv) return &k_cw2<O, false, false, false>;
  if (av && bv) return &k_cw2<O, true, true, true>;
  if (av) return &k_cw2<O, true, true, false>;
  if (bv) return &k_cw2<O, true, false, true>;
  return &k_cw2<O, true, false, false>;
}

// ---- dot, cross ----
template <bool DV, bool AV, bool BV>
void k_dot(Exec& x, const Instruction& in) {
  float* d = x.d(in.args[0]);
  const float* a = x.d(in.args[1]);
  const float* b = x.d(in.args[2]);
  int ac = x.cs(in.args[1]), bc = x.cs(in.args[2]);
  const float *ax = a, *ay = a + ac, *az = a + 2 * ac, *bx = b, *by = b + bc, *bz = b + 2 * bc;
  if constexpr (!DV) {
    d[0] = ax[0] * bx[0] + ay[0] * by[0] + az[0] * bz[0];
  } else {
    const int n = x.n;
    const bool full = x.all_on;
    const std::uint8_t* m = x.mask;
    for (int i = 0; i < n; ++i) {
      int ia = AV ? i : 0, ib = BV ? i : 0;
      float r = ax[ia] * bx[ib] + ay[ia] * by[ib] + az[ia] * bz[ib];
      d[i] = (full || m[i]) ? r : d[i];
    }
  }
}

void k_cross(Exec& x, const Instruction& in) {
  View d = view(x, in.args[0]), a = view(x, in.args[1]), b = view(x, in.args[2]);
  for_points(x, d.vs != 0, [&](int i) { d.set_t(i, a.t(i).cross(b.t(i))); });
}

template <class F>
KernelFn pick_dot(bool dv, bool av, bool bv) {
  if (!dv) return &k_dot<false, false, false>;
  if (av && bv) return &k_dot<true, true, true>;
  if (av) return &k_dot<true, true, false>;
  if (bv) return &k_dot<true, false, true>;
  return &k_dot<true, false, false>;
}

// ---- equality of triples / matrices / strings ----
template <bool NE>
void k_eq_multi(Exec& x, const Instruction& in) {
  View d = view(x, in.args[0]), a = view(x, in.args[1]), b = view(x, in.args[2]);
  int nc = in.aux & 0xff;
  if (in.aux & kScalarA) a.cs = 0;
  if (in.aux & kScalarB) b.cs = 0;
  for_points(x, d.vs != 0, [&](int i) {
    bool eq = true;
    for (int c = 0; c < nc; ++c) eq &= a.f(i, c) == b.f(i, c);
    d.fr(i) = (eq != NE) ? 1.0f : 0.0f;
  });
}

template <bool NE>
void k_eq_str(Exec& x, const Instruction& in) {
  View d = view(x, in.args[0]);
  const auto& a = x.str[in.args[1]];
  const auto& b = x.str[in.args[2]];
  bool av = x.v(in.args[1]), bv = x.v(in.args[2]);
  for_points(x, d.vs != 0, [&](int i) {
    bool eq = a[av ? i : 0] == b[bv ? i : 0];
    d.fr(i) = (eq != NE) ? 1.0f : 0.0f;
  });
}

void k_mov_str(Exec& x, const Instruction& in) {
  auto& d = x.str[in.args[0]];
  const auto& a = x.str[in.args[1]];
  bool dv = x.v(in.args[0]), av = x.v(in.args[1]);
  int elems = x.sym(in.args[0]).type.elements();
  int dn = dv ? x.n : 1, an = av ? x.n : 1;
  for (int e = 0; e < elems; ++e)
    for_points(x, dv, [&](int i) { d[e * dn + i] = a[e * an + (av ? i : 0)]; });
}

void k_mov_f2m(Exec& x, const Instruction& in) {
  View d = view(x, in.args[0]), a = view(x, in.args[1]);
  for_points(x, d.vs != 0, [&](int i) {
    float f = a.f(i);
    for (int k = 0; k < 16; ++k) d.fr(i, k) = (k % 5 == 0) ? f : 0.0f;
  });
}

// ---- matrices ----
void k_mat_mul(Exec& x, const Instruction& in) {
  View d = view(x, in.args[0]), a = view(x, in.args[1]), b = view(x, in.args[2]);
  for_points(x, d.vs != 0, [&](int i) { d.set_m(i, a.m(i) * b.m(i)); });
}
M44 safe_inverse(const M44& m, bool& ok) {
  float det = m.determinant();
  ok = det != 0.0f && std::isfinite(det);
  if (!ok) return M44();
  return m.inverse();
}
void k_mat_div(Exec& x, const Instruction& in) {
  View d = view(x, in.args[0]), a = view(x, in.args[1]), b = view(x, in.args[2]);
  for_points(x, d.vs != 0, [&](int i) {
    bool ok;
    M44 inv = safe_inverse(b.m(i), ok);
    if (!ok) ++x.faults[in.args[0]].div_zero;
    d.set_m(i, a.m(i) * inv);
  });
}
void k_float_div_mat(Exec& x, const Instruction& in) {
  View d = view(x, in.args[0]), a = view(x, in.args[1]), b = view(x, in.args[2]);
  for_points(x, d.vs != 0, [&](int i) {
    bool ok;
    M44 inv = safe_inverse(b.m(i), ok);
    if (!ok) ++x.faults[in.args[0]].div_zero;
    d.set_m(i, inv * a.f(i));
  });
}

// ---- select, constructors ----
void k_select(Exec& x, const Instruction& in) {
  View d = view(x, in.args[0]), c = view(x, in.args[1]), a = view(x, in.args[2]), b = view(x, in.args[3]);
  int nc = in.aux & 0xff;
  if (in.aux & kScalarA) a.cs = 0;
  if (in.aux & kScalarB) b.cs = 0;
  for_points(x, d.vs != 0, [&](int i) {
    bool t = c.f(i) != 0.0f;
    for (int k = 0; k < nc; ++k) d.fr(i, k) = t ? a.f(i, k) : b.f(i, k);
  });
}
void k_select_str(Exec& x, const Instruction& in) {
  auto& d = x.str[in.args[0]];
  View c = view(x, in.args[1]);
  const auto& a = x.str[in.args[2]];
  const auto& b = x.str[in.args[3]];
  bool dv = x.v(in.args[0]), av = x.v(in.args[2]), bv = x.v(in.args[3]);
  for_points(x, dv, [&](int i) { d[dv ? i : 0] = c.f(i) != 0.0f ? a[av ? i : 0] : b[bv ? i : 0]; });
}

void k_build(Exec& x, const Instruction& in) {
  int ds = in.args[0];
  float* d = x.d(ds);
  int dc = x.cs(ds);
  bool dv = x.v(ds);
  int nc = static_cast<int>(in.args.size()) - 1;
  for (int c = 0; c < nc; ++c) {
    int s = in.args[c + 1];
    if (dv) {
      if (x.v(s)) loop1<true>(x, d + c * dc, x.d(s), OpMov::f);
      else loop1<false>(x, d + c * dc, x.d(s), OpMov::f);
    } else {
      d[c * dc] = x.d(s)[0];
    }
  }
}

// ---- components, elements ----
int clamp_index(Exec& x, int dst, float fi, int hi) {
  int k = static_cast<int>(std::floor(fi));
  if (k < 0 || k >= hi || !std::isfinite(fi)) {
    ++x.faults[dst].domain;
    if (x.faults[dst].domain == 1)
      report_once(x, "index " + std::to_string(fi) + " out of range [0," + std::to_string(hi - 1) + "] for '" + x.sym(dst).name + "'");
    k = k < 0 || !std::isfinite(fi) ? 0 : hi - 1;
  }
  return k;
}
void k_compget(Exec& x, const Instruction& in) {
  View d = view(x, in.args[0]), a = view(x, in.args[1]), i = view(x, in.args[2]);
  for_points(x, d.vs != 0, [&](int p) { d.fr(p) = a.f(p, clamp_index(x, in.args[0], i.f(p), 3)); });
}
void k_compset(Exec& x, const Instruction& in) {
  View d = view(x, in.args[0]), i = view(x, in.args[1]), v = view(x, in.args[2]);
  for_points(x, d.vs != 0, [&](int p) { d.fr(p, clamp_index(x, in.args[0], i.f(p), 3)) = v.f(p); });
}
void k_mxget(Exec& x, const Instruction& in) {
  View d = view(x, in.args[0]), m = view(x, in.args[1]), r = view(x, in.args[2]), c = view(x, in.args[3]);
  for_points(x, d.vs != 0, [&](int p) {
    int rr = clamp_index(x, in.args[0], r.f(p), 4), cc = clamp_index(x, in.args[0], c.f(p), 4);
    d.fr(p) = m.f(p, rr * 4 + cc);
  });
}
void k_mxset(Exec& x, const Instruction& in) {
  View m = view(x, in.args[0]), r = view(x, in.args[1]), c = view(x, in.args[2]), v = view(x, in.args[3]);
  for_points(x, m.vs != 0, [&](int p) {
    int rr = clamp_index(x, in.args[0], r.f(p), 4), cc = clamp_index(x, in.args[0], c.f(p), 4);
    m.fr(p, rr * 4 + cc) = v.f(p);
  });
}
void k_arrget(Exec& x, const Instruction& in) {
  int ds = in.args[0], as = in.args[1];
  const Symbol& arr = x.sym(as);
  View i = view(x, in.args[2]);
  bool dv = x.v(ds);
  if (arr.type.base == BaseType::String) {
    auto& d = x.str[ds];
    const auto& a = x.str[as];
    int an = x.v(as) ? x.n : 1;
    for_points(x, dv, [&](int p) {
      int e = clamp_index(x, ds, i.f(p), arr.type.array_len);
      d[dv ? p : 0] = a[e * an + (x.v(as) ? p : 0)];
    });
    return;
  }
  View d = view(x, ds), a = view(x, as);
  int nc = arr.type.ncomp();
  for_points(x, dv, [&](int p) {
    int e = clamp_index(x, ds, i.f(p), arr.type.array_len);
    for (int c = 0; c < nc; ++c) d.fr(p, c) = a.f(p, e * nc + c);
  });
}
void k_arrset(Exec& x, const Instruction& in) {
  int as = in.args[0], vs = in.args[2];
  const Symbol& arr = x.sym(as);
  View i = view(x, in.args[1]);
  bool av = x.v(as);
  if (arr.type.base == BaseType::String) {
    auto& a = x.str[as];
    const auto& v = x.str[vs];
    int an = av ? x.n : 1;
    for_points(x, av, [&](int p) {
      int e = clamp_index(x, as, i.f(p), arr.type.array_len);
      a[e * an + (av ? p : 0)] = v[x.v(vs) ? p : 0];
    });
    return;
  }
  View a = view(x, as), v = view(x, vs);
  int nc = arr.type.ncomp();
  bool vscalar = x.sym(vs).type.base == BaseType::Float && nc == 3;
  for_points(x, av, [&](int p) {
    int e = clamp_index(x, as, i.f(p), arr.type.array_len);
    for (int c = 0; c < nc; ++c) a.fr(p, e * nc + c) = v.f(p, vscalar ? 0 : c);
  });
}

// ---- fromspace ----
V3 xform_point(const M44& m, const V3& p) {
  V3 r;
  m.multVecMatrix(p, r);
  return r;
}
void k_fromspace(Exec& x, const Instruction& in) {
  int ds = in.args[0];
  View d = view(x, ds), a = view(x, in.args[1]);
  BaseType b = x.sym(ds).type.base;
  if (b == BaseType::Color) {
    auto sp = lib::color_space_from_name(in.str);
    if (!sp) {
      report_once(x, "unknown color space '" + in.str + "'");
      for_points(x, d.vs != 0, [&](int i) { d.set_t(i, a.t(i)); });
      return;
    }
    for_points(x, d.vs != 0, [&](int i) { d.set_t(i, lib::space_to_rgb(*sp, a.t(i))); });
    return;
  }
  M44 m;
  space_to_current(x, in.str, m);
  if (b == BaseType::Matrix) {
    bool ok;
    M44 inv = safe_inverse(m, ok);
    for_points(x, d.vs != 0, [&](int i) { d.set_m(i, inv * a.m(i)); });
  } else if (b == BaseType::Point) {
    for_points(x, d.vs != 0, [&](int i) { d.set_t(i, xform_point(m, a.t(i))); });
  } else if (b == BaseType::Vector) {
    for_points(x, d.vs != 0, [&](int i) {
      V3 r;
      m.multDirMatrix(a.t(i), r);
      d.set_t(i, r);
    });
  } else {
    bool ok;
    M44 nt = safe_inverse(m, ok).transposed();
    for_points(x, d.vs != 0, [&](int i) {
      V3 r;
      nt.multDirMatrix(a.t(i), r);
      d.set_t(i, r);
    });
  }
}

bool same_elem_class(const Symbol& a, const Symbol& b) {
  if (a.type.elements() != b.type.elements() && (a.type.is_array() || b.type.is_array())) return false;
  if (a.type.is_triple() && b.type.is_triple()) return true;
  return a.type.base == b.type.base;
}

}  // namespace

bool choose_kernel(const Program& prog, Instruction& in, std::string& err) {
  const auto& S = prog.symbols();
  auto sy = [&](int k) -> const Symbol& { return S[in.args[k]]; };
  auto name = [&](int k) { return "'" + sy(k).name + "' (" + type_name(sy(k).type) + ")"; };
  std::string opn(op_name(in.op));
  // storage rule
  {
    std::string_view sig = op_signature(in.op);
    int ai = 0;
    bool any_varying_read = false;
    int dst = -1;
    for (char c : sig) {
      if (c == ' ' || c == 's' || c == 'b') continue;
      if (c == 'w' || c == 'm') dst = in.args[ai];
      if ((c == 'r' || c == 'm') && S[in.args[ai]].varying) any_varying_read = true;
      ++ai;
    }
    if (dst >= 0 && !S[dst].varying && any_varying_read) {
      err = "'" + opn + "': uniform destination '" + S[dst].name + "' with a varying operand";
      return false;
    }
    if (dst >= 0 && S[dst].kind == SymKind::Const) {
      err = "'" + opn + "': constant '" + S[dst].name + "' is written";
      return false;
    }
  }
  auto bad = [&]() {
    err = "no '" + opn + "' kernel for these operand types:";
    for (std::size_t k = 0; k < in.args.size(); ++k) err += " " + name(static_cast<int>(k));
    return false;
  };
  auto V = [&](int k) { return S[in.args[k]].varying; };
  auto C = [&](int k) { return cls(sy(k)); };
  bool dv = V(0);
  switch (in.op) {
    case Op::op_mov: {
      Cls d = C(0), a = C(1);
      if (d == Cls::S && a == Cls::S) { in.kernel = &k_mov_str; return true; }
      if (d == Cls::Arr && a == Cls::Arr) {
        if (!same_elem_class(sy(0), sy(1))) return bad();
        if (sy(0).type.base == BaseType::String) { in.kernel = &k_mov_str; return true; }
        in.aux = sy(0).type.ncomp() * sy(0).type.elements();
        in.kernel = pick1<OpMov>(dv, V(1));
        return true;
      }
      if (d == Cls::M && a == Cls::F) { in.kernel = &k_mov_f2m; return true; }
      if (d == Cls::F && a == Cls::F) { in.aux = 1; }
      else if (d == Cls::T && a == Cls::T) { in.aux = 3; }
      else if (d == Cls::T && a == Cls::F) { in.aux = 3 | kScalarA; }
      else if (d == Cls::M && a == Cls::M) { in.aux = 16; }
      else return bad();
      in.kernel = pick1<OpMov>(dv, V(1));
      return true;
    }
    case Op::op_neg: case Op::op_not: {
      Cls d = C(0), a = C(1);
      if (d != a || d == Cls::S || d == Cls::Arr) return bad();
      if (in.op == Op::op_not && d != Cls::F) return bad();
      in.aux = sy(0).type.ncomp();
      in.kernel = in.op == Op::op_neg ? pick1<OpNeg>(dv, V(1)) : pick1<OpNot>(dv, V(1));
      return true;
    }
    case Op::op_add: case Op::op_sub: case Op::op_mul: case Op::op_div: {
      Cls d = C(0), a = C(1), b = C(2);
      bool av = V(1), bv = V(2);
      if (d == Cls::M && a == Cls::M && b == Cls::M && (in.op == Op::op_mul || in.op == Op::op_div)) {
        in.kernel = in.op == Op::op_mul ? &k_mat_mul : &k_mat_div;
        return true;
      }
      if (d == Cls::M && a == Cls::F && b == Cls::M && in.op == Op::op_div) {
        in.kernel = &k_float_div_mat;
        return true;
      }
      int nc;
      if (d == Cls::F) {
        if (a != Cls::F || b != Cls::F) return bad();
        nc = 1;
      } else if (d == Cls::T || d == Cls::M) {
        if ((a != d && a != Cls::F) || (b != d && b != Cls::F)) return bad();
        nc = d == Cls::T ? 3 : 16;
        if (d == Cls::M && (in.op == Op::op_add || in.op == Op::op_sub) && (a == Cls::F || b == Cls::F)) return bad();
      } else {
        return bad();
      }
      in.aux = nc | (a == Cls::F && nc > 1 ? kScalarA : 0) | (b == Cls::F && nc > 1 ? kScalarB : 0);
      switch (in.op) {
        case Op::op_add: in.kernel = pick2<OpAdd>(dv, av, bv); break;
        case Op::op_sub: in.kernel = pick2<OpSub>(dv, av, bv); break;
        case Op::op_mul: in.kernel = pick2<OpMul>(dv, av, bv); break;
        default: in.kernel = pick2<OpDiv>(dv, av, bv); break;
      }
      return true;
    }
    case Op::op_dot:
      if (C(0) != Cls::F || C(1) != Cls::T || C(2) != Cls::T) return bad();
      in.kernel = pick_dot<void>(dv, V(1), V(2));
      return true;
    case Op::op_cross:
      if (C(0) != Cls::T || C(1) != Cls::T || C(2) != Cls::T) return bad();
      in.kernel = &k_cross;
      return true;
    case Op::op_eq: case Op::op_ne: {
      if (C(0) != Cls::F) return bad();
      Cls a = C(1), b = C(2);
      bool ne = in.op == Op::op_ne;
      if (a == Cls::S && b == Cls::S) { in.kernel = ne ? &k_eq_str<true> : &k_eq_str<false>; return true; }
      if (a == Cls::F && b == Cls::F) {
        in.aux = 1;
        in.kernel = ne ? pick2<OpNe>(dv, V(1), V(2)) : pick2<OpEq>(dv, V(1), V(2));
        return true;
      }
      if ((a == Cls::T || a == Cls::M || a == Cls::F) && (b == Cls::T || b == Cls::M || b == Cls::F)) {
        Cls k = a == Cls::F ? b : a;
        if ((a != Cls::F && a != k) || (b != Cls::F && b != k)) return bad();
        in.aux = (k == Cls::T ? 3 : 16) | (a == Cls::F ? kScalarA : 0) | (b == Cls::F ? kScalarB : 0);
        in.kernel = ne ? &k_eq_multi<true> : &k_eq_multi<false>;
        return true;
      }
      return bad();
    }
    case Op::op_lt: case Op::op_le: case Op::op_gt: case Op::op_ge: case Op::op_and: case Op::op_or:
      if (C(0) != Cls::F || C(1) != Cls::F || C(2) != Cls::F) return bad();
      in.aux = 1;
      switch (in.op) {
        case Op::op_lt: in.kernel = pick2<OpLt>(dv, V(1), V(2)); break;
        case Op::op_le: in.kernel = pick2<OpLe>(dv, V(1), V(2)); break;
        case Op::op_gt: in.kernel = pick2<OpGt>(dv, V(1), V(2)); break;
        case Op::op_ge: in.kernel = pick2<OpGe>(dv, V(1), V(2)); break;
        case Op::op_and: in.kernel = pick2<OpAnd>(dv, V(1), V(2)); break;
        default: in.kernel = pick2<OpOr>(dv, V(1), V(2)); break;
      }
      return true;
    case Op::op_select: {
      Cls d = C(0), c = C(1), a = C(2), b = C(3);
      if (c != Cls::F) return bad();
      if (d == Cls::S) {
        if (a != Cls::S || b != Cls::S) return bad();
        in.kernel = &k_select_str;
        return true;
      }
      if (d == Cls::Arr) return bad();
      if ((a != d && !(a == Cls::F && d == Cls::T)) || (b != d && !(b == Cls::F && d == Cls::T))) return bad();
      in.aux = sy(0).type.ncomp() | (a != d ? kScalarA : 0) | (b != d ? kScalarB : 0);
      in.kernel = &k_select;
      return true;
    }
    case Op::op_triple:
      if (C(0) != Cls::T || C(1) != Cls::F || C(2) != Cls::F || C(3) != Cls::F) return bad();
      in.kernel = &k_build;
      return true;
    case Op::op_matrix:
      if (C(0) != Cls::M) return bad();
      for (int k = 1; k <= 16; ++k)
        if (C(k) != Cls::F) return bad();
      in.kernel = &k_build;
      return true;
    case Op::op_fromspace:
      if (!((C(0) == Cls::T && C(1) == Cls::T) || (C(0) == Cls::M && C(1) == Cls::M))) return bad();
      in.kernel = &k_fromspace;
      return true;
    case Op::op_compget:
      if (C(0) != Cls::F || C(1) != Cls::T || C(2) != Cls::F) return bad();
      in.kernel = &k_compget;
      return true;
    case Op::op_compset:
      if (C(0) != Cls::T || C(1) != Cls::F || C(2) != Cls::F) return bad();
      in.kernel = &k_compset;
      return true;
    case Op::op_mxget:
      if (C(0) != Cls::F || C(1) != Cls::M || C(2) != Cls::F || C(3) != Cls::F) return bad();
      in.kernel = &k_mxget;
      return true;
    case Op::op_mxset:
      if (C(0) != Cls::M || C(1) != Cls::F || C(2) != Cls::F || C(3) != Cls::F) return bad();
      in.kernel = &k_mxset;
      return true;
    case Op::op_arrget: {
      const Symbol& arr = sy(1);
      if (!arr.type.is_array() || C(2) != Cls::F || sy(0).type.is_array()) return bad();
      Symbol elem = arr;
      elem.type.array_len = 0;
      if (!same_elem_class(sy(0), elem)) return bad();
      in.kernel = &k_arrget;
      return true;
    }
    case Op::op_arrset: {
      const Symbol& arr = sy(0);
      if (!arr.type.is_array() || C(1) != Cls::F || sy(2).type.is_array()) return bad();
      Symbol elem = arr;
      elem.type.array_len = 0;
      if (!same_elem_class(sy(2), elem) && !(elem.type.is_triple() && C(2) == Cls::F)) return bad();
      in.kernel = &k_arrset;
      return true;
    }
    default:
      err = "'" + opn + "' has no kernel";
      return false;
  }
}

}  // namespace slander::detail
