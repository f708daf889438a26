// Typed kernels of the plain (non-control, non-call) ops and the loader's choice among them:
// the kernel rules of opcodes.def (OPK rows: operand classes -> kernel, components).
// Component-wise ops treat a symbol as ncomp (x elements) arrays; a float operand of a triple or
// matrix op is broadcast by giving it component step 0. Each kernel is instantiated for the
// storage of its operands (uniform/varying) so that the inner loops are tight and vectorise.
#include <cstring>

#include <fmt/format.h>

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

// Instruction::aux of these kernels: the component count in the low 16 bits, and one bit per
// operand that is a float broadcast over the components (the rules' 'f').
constexpr int kCompMask = 0xffff;
constexpr int scalar_bit(int operand) { return 0x10000 << operand; }

template <class O, bool DV, bool AV>
void k_cw1(Exec& x, const Instruction& in) {
  int ds = in.args[0], as = in.args[1];
  int nc = in.aux & kCompMask;
  float* d = x.d(ds);
  const float* a = x.d(as);
  int dc = x.cs(ds), ac = (in.aux & scalar_bit(1)) ? 0 : x.cs(as);
  for (int c = 0; c < nc; ++c) {
    if constexpr (DV) loop1<AV>(x, d + c * dc, a + c * ac, O::f);
    else d[c * dc] = O::f(a[c * ac]);
  }
}

template <class O, bool DV, bool AV, bool BV>
void k_cw2(Exec& x, const Instruction& in) {
  int ds = in.args[0], as = in.args[1], bs = in.args[2];
  int nc = in.aux & kCompMask;
  float* d = x.d(ds);
  const float* a = x.d(as);
  const float* b = x.d(bs);
  int dc = x.cs(ds), ac = (in.aux & scalar_bit(1)) ? 0 : x.cs(as),
      bc = (in.aux & scalar_bit(2)) ? 0 : x.cs(bs);
  for (int c = 0; c < nc; ++c) {
    if constexpr (DV) loop2<AV, BV>(x, d + c * dc, a + c * ac, b + c * bc, O::f);
    else d[c * dc] = O::f(a[c * ac], b[c * bc]);
  }
  if constexpr (std::is_same_v<O, OpDiv>) {
    // count divisions by zero at active points
    int bcnt = BV ? x.n : 1;
    int zeros = 0;
    for (int c = 0; c < ((in.aux & scalar_bit(2)) ? 1 : nc); ++c)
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
  int nc = in.aux & kCompMask;
  if (in.aux & scalar_bit(1)) a.cs = 0;
  if (in.aux & scalar_bit(2)) b.cs = 0;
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
  int nc = in.aux & kCompMask;
  if (in.aux & scalar_bit(2)) a.cs = 0;
  if (in.aux & scalar_bit(3)) b.cs = 0;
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
// The fault counts against `dst` (the variable written); the message names `indexed`, the
// variable the user indexed (for an array read, not the temporary it is read into).
int clamp_index(Exec& x, int dst, int indexed, float fi, int hi) {
  int k = static_cast<int>(std::floor(fi));
  if (k < 0 || k >= hi || !std::isfinite(fi)) {
    ++x.faults[dst].domain;
    if (x.faults[dst].domain == 1)
      report_once(x, fmt::format("index {:g} out of range [0,{}] for '{}'", fi, hi - 1, x.sym(indexed).name));
    k = k < 0 || !std::isfinite(fi) ? 0 : hi - 1;
  }
  return k;
}
void k_compget(Exec& x, const Instruction& in) {
  View d = view(x, in.args[0]), a = view(x, in.args[1]), i = view(x, in.args[2]);
  for_points(x, d.vs != 0, [&](int p) { d.fr(p) = a.f(p, clamp_index(x, in.args[0], in.args[1], i.f(p), 3)); });
}
void k_compset(Exec& x, const Instruction& in) {
  View d = view(x, in.args[0]), i = view(x, in.args[1]), v = view(x, in.args[2]);
  for_points(x, d.vs != 0, [&](int p) { d.fr(p, clamp_index(x, in.args[0], in.args[0], i.f(p), 3)) = v.f(p); });
}
void k_mxget(Exec& x, const Instruction& in) {
  View d = view(x, in.args[0]), m = view(x, in.args[1]), r = view(x, in.args[2]), c = view(x, in.args[3]);
  for_points(x, d.vs != 0, [&](int p) {
    int rr = clamp_index(x, in.args[0], in.args[1], r.f(p), 4), cc = clamp_index(x, in.args[0], in.args[1], c.f(p), 4);
    d.fr(p) = m.f(p, rr * 4 + cc);
  });
}
void k_mxset(Exec& x, const Instruction& in) {
  View m = view(x, in.args[0]), r = view(x, in.args[1]), c = view(x, in.args[2]), v = view(x, in.args[3]);
  for_points(x, m.vs != 0, [&](int p) {
    int rr = clamp_index(x, in.args[0], in.args[0], r.f(p), 4), cc = clamp_index(x, in.args[0], in.args[0], c.f(p), 4);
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
      int e = clamp_index(x, ds, as, i.f(p), arr.type.array_len);
      d[dv ? p : 0] = a[e * an + (x.v(as) ? p : 0)];
    });
    return;
  }
  View d = view(x, ds), a = view(x, as);
  int nc = arr.type.ncomp();
  for_points(x, dv, [&](int p) {
    int e = clamp_index(x, ds, as, i.f(p), arr.type.array_len);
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
      int e = clamp_index(x, as, as, i.f(p), arr.type.array_len);
      a[e * an + (av ? p : 0)] = v[x.v(vs) ? p : 0];
    });
    return;
  }
  View a = view(x, as), v = view(x, vs);
  int nc = arr.type.ncomp();
  bool vscalar = x.sym(vs).type.base == BaseType::Float && nc == 3;
  for_points(x, av, [&](int p) {
    int e = clamp_index(x, as, as, i.f(p), arr.type.array_len);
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

// ---- the kernel rules of opcodes.def ----

// The scalar function of a component-wise op, instantiated for the operands' storage.
KernelFn pick_cw(Op op, bool dv, bool av, bool bv) {
  switch (op) {
    case Op::op_mov: return pick1<OpMov>(dv, av);
    case Op::op_neg: return pick1<OpNeg>(dv, av);
    case Op::op_not: return pick1<OpNot>(dv, av);
    case Op::op_add: return pick2<OpAdd>(dv, av, bv);
    case Op::op_sub: return pick2<OpSub>(dv, av, bv);
    case Op::op_mul: return pick2<OpMul>(dv, av, bv);
    case Op::op_div: return pick2<OpDiv>(dv, av, bv);
    case Op::op_eq: return pick2<OpEq>(dv, av, bv);
    case Op::op_ne: return pick2<OpNe>(dv, av, bv);
    case Op::op_lt: return pick2<OpLt>(dv, av, bv);
    case Op::op_le: return pick2<OpLe>(dv, av, bv);
    case Op::op_gt: return pick2<OpGt>(dv, av, bv);
    case Op::op_ge: return pick2<OpGe>(dv, av, bv);
    case Op::op_and: return pick2<OpAnd>(dv, av, bv);
    case Op::op_or: return pick2<OpOr>(dv, av, bv);
    default: return nullptr;
  }
}

struct KernelRule {
  Op op;
  std::string_view operands;  // class letters separated by spaces
  KernelFn kernel;            // null: a family (CW / DOT), picked for the operands' storage
  bool dot;
  int comps;
};

#define OPK_KERNEL_CW nullptr, false
#define OPK_KERNEL_DOT nullptr, true
#define OPK_KERNEL_mov_str &k_mov_str, false
#define OPK_KERNEL_mov_f2m &k_mov_f2m, false
#define OPK_KERNEL_mat_mul &k_mat_mul, false
#define OPK_KERNEL_mat_div &k_mat_div, false
#define OPK_KERNEL_float_div_mat &k_float_div_mat, false
#define OPK_KERNEL_cross &k_cross, false
#define OPK_KERNEL_eq_str &k_eq_str<false>, false
#define OPK_KERNEL_ne_str &k_eq_str<true>, false
#define OPK_KERNEL_eq_multi &k_eq_multi<false>, false
#define OPK_KERNEL_ne_multi &k_eq_multi<true>, false
#define OPK_KERNEL_select &k_select, false
#define OPK_KERNEL_select_str &k_select_str, false
#define OPK_KERNEL_build &k_build, false
#define OPK_KERNEL_fromspace &k_fromspace, false
#define OPK_KERNEL_compget &k_compget, false
#define OPK_KERNEL_compset &k_compset, false
#define OPK_KERNEL_mxget &k_mxget, false
#define OPK_KERNEL_mxset &k_mxset, false
#define OPK_KERNEL_arrget &k_arrget, false
#define OPK_KERNEL_arrset &k_arrset, false
const KernelRule kRules[] = {
#define OP(name, signature, flags)
#define OPK(op, operands, kernel, comps) {Op::op_##op, operands, OPK_KERNEL_##kernel, comps},
#include "slander/opcodes.def"
#undef OPK
#undef OP
};

// Whether operand `k` (of class `c`) fits the rule's letter `want`.
bool fits(char want, Cls c, const Symbol& s) {
  switch (want) {
    case 'F': case 'f': return c == Cls::F;
    case 'T': return c == Cls::T;
    case 'M': return c == Cls::M;
    case 'S': return c == Cls::S;
    case 'A': return c == Cls::Arr && s.type.base != BaseType::String;
    case 'Q': return c == Cls::Arr && s.type.base == BaseType::String;
    default: return false;
  }
}

// The array rules' agreement of element classes (see opcodes.def).
bool arrays_agree(Op op, const Instruction& in, const std::vector<Symbol>& S) {
  auto elem = [](Symbol s) {
    s.type.array_len = 0;
    return s;
  };
  const Symbol& a = S[in.args[0]];
  const Symbol& b = S[in.args[1]];
  switch (op) {
    case Op::op_mov: return same_elem_class(a, b);
    case Op::op_arrget: return same_elem_class(a, elem(b));
    case Op::op_arrset: {
      const Symbol& v = S[in.args[2]];
      Symbol e = elem(a);
      return same_elem_class(v, e) || (e.type.is_triple() && cls(v) == Cls::F);
    }
    default: return true;
  }
}

}  // namespace

bool choose_kernel(const Program& prog, Instruction& in, std::string& err) {
  const auto& S = prog.symbols();
  std::string opn(op_name(in.op));
  // Storage: a uniform destination cannot take a varying value; constants are never written.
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
  // The first of the op's rules whose operand classes match.
  const int nargs = static_cast<int>(in.args.size());
  bool has_rules = false;
  for (const KernelRule& r : kRules) {
    if (r.op != in.op) continue;
    has_rules = true;
    int k = 0, scalars = 0;
    bool match = true, arrays = false;
    for (char want : r.operands) {
      if (want == ' ') continue;
      if (k >= nargs || !fits(want, cls(S[in.args[k]]), S[in.args[k]])) {
        match = false;
        break;
      }
      if (want == 'f') scalars |= scalar_bit(k);
      arrays |= want == 'A' || want == 'Q';
      ++k;
    }
    if (!match || k != nargs || (arrays && !arrays_agree(in.op, in, S))) continue;
    const Symbol& d = S[in.args[0]];
    int comps = r.comps < 0 ? d.type.ncomp() * d.type.elements() : r.comps;
    bool dv = d.varying, av = nargs > 1 && S[in.args[1]].varying,
         bv = nargs > 2 && S[in.args[2]].varying;
    if (r.dot) in.kernel = pick_dot<void>(dv, av, bv);
    else if (r.kernel) in.kernel = r.kernel;
    else in.kernel = pick_cw(in.op, dv, av, bv);
    in.aux = comps | scalars;
    return true;
  }
  if (!has_rules) {
    err = "'" + opn + "' has no kernel";
    return false;
  }
  err = "no '" + opn + "' kernel for these operand types:";
  for (int k = 0; k < nargs; ++k)
    err += " '" + S[in.args[k]].name + "' (" + type_name(S[in.args[k]].type) + ")";
  return false;
}

}  // namespace slander::detail
