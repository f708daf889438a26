// Kernels of the geometric, colour and matrix built-ins (RISpec §15.2-15.4): components,
// length/normalize/distance, ptlined, rotate, area, faceforward, reflect/refract/fresnel, the
// transform family (named spaces through the renderer), depth, calculatenormal, ctransform and
// the matrix helpers.
#include <cmath>

#include "builtins_common.h"
#include "lib/color_spaces.h"
#include "lib/matrix_ops.h"
#include "unit_vectors.h"

namespace slander::detail {

namespace {

template <int C>
void k_xcomp(Exec& x, const Instruction& in) {
  View d = view(x, in.args[0]), a = view(x, in.args[1]);
  for_points(x, d.vs != 0, [&](int i) { d.fr(i) = a.f(i, C); });
}
template <int C>
void k_setxcomp(Exec& x, const Instruction& in) {
  View d = view(x, in.args[0]), a = view(x, in.args[1]);
  for_points(x, d.vs != 0, [&](int i) { d.fr(i, C) = a.f(i); });
}

// Generic point-wise kernel: F(x, i, views...) where views are dst then args.
template <class F>
void pointwise(Exec& x, const Instruction& in, F&& f) {
  View v[12];
  int na = std::min<int>(static_cast<int>(in.args.size()), 12);
  for (int k = 0; k < na; ++k) v[k] = view(x, in.args[k]);
  bool varying = false;
  for (int k = 0; k < na; ++k) varying |= v[k].vs != 0 && x.sym(in.args[k]).kind != SymKind::Const;
  varying |= v[0].vs != 0;
  for_points(x, varying, [&](int i) { f(i, v); });
}

void k_length(Exec& x, const Instruction& in) {
  pointwise(x, in, [](int i, View* v) { v[0].fr(i) = v[1].t(i).length(); });
}
void k_normalize(Exec& x, const Instruction& in) {
  View d = view(x, in.args[0]), a = view(x, in.args[1]);
  if (d.vs && a.vs && x.all_on) {  // the whole grid: one vectorised loop, the same values
    const float* src[3] = {a.p, a.p + a.cs, a.p + 2 * a.cs};
    float* dst[3] = {d.p, d.p + d.cs, d.p + 2 * d.cs};
    unit_soa<false>(x.n, src, 1, dst);
    return;
  }
  pointwise(x, in, [](int i, View* v) {
    V3 a = v[1].t(i);
    float l = a.length();
    v[0].set_t(i, l > 0.0f ? a / l : V3(0.0f));
  });
}
void k_distance(Exec& x, const Instruction& in) {
  pointwise(x, in, [](int i, View* v) { v[0].fr(i) = (v[1].t(i) - v[2].t(i)).length(); });
}
void k_ptlined(Exec& x, const Instruction& in) {
  pointwise(x, in, [](int i, View* v) {
    V3 q = v[1].t(i), p1 = v[2].t(i), p2 = v[3].t(i);
    V3 d = p2 - p1;
    float l2 = d.dot(d);
    float t = l2 > 0.0f ? std::clamp((q - p1).dot(d) / l2, 0.0f, 1.0f) : 0.0f;
    v[0].fr(i) = (q - (p1 + d * t)).length();
  });
}
void k_rotate_p(Exec& x, const Instruction& in) {
  pointwise(x, in, [](int i, View* v) {
    v[0].set_t(i, lib::rotate_point(v[1].t(i), v[2].f(i), v[3].t(i), v[4].t(i)));
  });
}
void k_area(Exec& x, const Instruction& in) {
  int d = in.args[0], p = in.args[1];
  View dv = view(x, d);
  if (!x.v(p)) {
    for_points(x, dv.vs != 0, [&](int i) { dv.fr(i) = 0.0f; });
    return;
  }
  float* u[3];
  float* w[3];
  for (int c = 0; c < 3; ++c) {
    u[c] = x.scratch(kScratchDerivU + c, x.stride);
    w[c] = x.scratch(kScratchDerivV + c, x.stride);
    deriv_u(x, x.d(p) + c * x.cs(p), u[c]);
    deriv_v(x, x.d(p) + c * x.cs(p), w[c]);
  }
  const float* gdu = grid_du(x);
  const float* gdv = grid_dv(x);
  for_points(x, true, [&](int i) {
    V3 a(u[0][i], u[1][i], u[2][i]), b(w[0][i], w[1][i], w[2][i]);
    dv.fr(i) = ((a * gdu[i]).cross(b * gdv[i])).length();
  });
}
void k_calculatenormal(Exec& x, const Instruction& in) {
  int d = in.args[0], p = in.args[1];
  View dv = view(x, d);
  if (!x.v(p)) {
    for_points(x, dv.vs != 0, [&](int i) { dv.set_t(i, V3(0.0f)); });
    return;
  }
  float* u[3];
  float* w[3];
  for (int c = 0; c < 3; ++c) {
    u[c] = x.scratch(kScratchDerivU + c, x.stride);
    w[c] = x.scratch(kScratchDerivV + c, x.stride);
    deriv_u(x, x.d(p) + c * x.cs(p), u[c]);
    deriv_v(x, x.d(p) + c * x.cs(p), w[c]);
  }
  const ShadingGrid& g = *x.ctx->grid;
  const float* ng[3] = {g.comp(Global::Ng, 0), g.comp(Global::Ng, 1), g.comp(Global::Ng, 2)};
  for_points(x, true, [&](int i) {
    V3 n = V3(u[0][i], u[1][i], u[2][i]).cross(V3(w[0][i], w[1][i], w[2][i]));
    // Orientation: follow the geometric normal the renderer computed for this surface.
    V3 ngv(ng[0][i], ng[1][i], ng[2][i]);
    if (ngv.dot(n) < 0.0f) n = -n;
    dv.set_t(i, n);
  });
}
void k_faceforward(Exec& x, const Instruction& in) {
  const ShadingGrid& g = *x.ctx->grid;
  bool has_ref = in.args.size() > 3;
  View d = view(x, in.args[0]), n = view(x, in.args[1]), iv = view(x, in.args[2]);
  View ref = has_ref ? view(x, in.args[3]) : View{const_cast<float*>(g.comp(Global::Ng, 0)), g.stride(), 1};
  bool varying = d.vs != 0;
  if (varying && n.vs && iv.vs && ref.vs && x.all_on) {  // the whole grid, as one vectorised loop
    const float *n0 = n.p, *n1 = n.p + n.cs, *n2 = n.p + 2 * n.cs;
    const float *i0 = iv.p, *i1 = iv.p + iv.cs, *i2 = iv.p + 2 * iv.cs;
    const float *r0 = ref.p, *r1 = ref.p + ref.cs, *r2 = ref.p + 2 * ref.cs;
    float *d0 = d.p, *d1 = d.p + d.cs, *d2 = d.p + 2 * d.cs;
    for (int i = 0; i < x.n; ++i) {
      bool flip = (-i0[i]) * r0[i] + (-i1[i]) * r1[i] + (-i2[i]) * r2[i] < 0.0f;
      float a = n0[i], b = n1[i], c = n2[i];
      d0[i] = flip ? -a : a;
      d1[i] = flip ? -b : b;
      d2[i] = flip ? -c : c;
    }
    return;
  }
  for_points(x, varying, [&](int i) {
    V3 nn = n.t(i);
    d.set_t(i, (-iv.t(i)).dot(ref.t(i)) < 0.0f ? -nn : nn);
  });
}
void k_reflect(Exec& x, const Instruction& in) {
  pointwise(x, in, [](int i, View* v) {
    V3 I = v[1].t(i), N = v[2].t(i);
    v[0].set_t(i, I - N * (2.0f * I.dot(N)));
  });
}
V3 refract_v(const V3& I, const V3& N, float eta) {
  float idotn = I.dot(N);
  float k = 1.0f - eta * eta * (1.0f - idotn * idotn);
  return k < 0.0f ? V3(0.0f) : I * eta - N * (eta * idotn + std::sqrt(k));
}
void k_refract(Exec& x, const Instruction& in) {
  pointwise(x, in, [](int i, View* v) { v[0].set_t(i, refract_v(v[1].t(i), v[2].t(i), v[3].f(i))); });
}
// fresnel(I, N, eta, Kr, Kt [, R, T]) (no result operand): the RISpec/BMRT formulation.
void k_fresnel(Exec& x, const Instruction& in) {
  bool dirs = in.args.size() >= 7;
  View I = view(x, in.args[0]), N = view(x, in.args[1]), E = view(x, in.args[2]);
  View Kr = view(x, in.args[3]), Kt = view(x, in.args[4]);
  View R, T;
  if (dirs) {
    R = view(x, in.args[5]);
    T = view(x, in.args[6]);
  }
  bool varying = Kr.vs || Kt.vs;
  for_points(x, varying, [&](int i) {
    V3 In = I.t(i), Nn = N.t(i);
    float il = In.length(), nl = Nn.length();
    if (il > 0) In /= il;
    if (nl > 0) Nn /= nl;
    float eta = E.f(i);
    float c = -In.dot(Nn);
    float g2 = 1.0f / (eta * eta) - 1.0f + c * c;
    float kr;
    if (g2 < 0.0f) {
      kr = 1.0f;
    } else {
      float g = std::sqrt(g2);
      float a = (g - c) / (g + c), b = (c * (g + c) - 1.0f) / (c * (g - c) + 1.0f);
      kr = 0.5f * a * a * (1.0f + b * b);
      kr = std::clamp(kr, 0.0f, 1.0f);
    }
    Kr.fr(i) = kr;
    Kt.fr(i) = 1.0f - kr;
    if (dirs) {
      if (R.vs || i == 0) R.set_t(i, In - Nn * (2.0f * In.dot(Nn)));
      if (T.vs || i == 0) T.set_t(i, refract_v(In, Nn, eta));
    }
  });
}

// transform family. MODE: 0 point, 1 vector, 2 normal.
V3 apply(int mode, const M44& m, const V3& p) {
  V3 r;
  if (mode == 0) m.multVecMatrix(p, r);
  else if (mode == 1) m.multDirMatrix(p, r);
  else {
    M44 nt = m.inverse().transposed();
    nt.multDirMatrix(p, r);
  }
  return r;
}
// current -> space
M44 to_space(Exec& x, const std::string& space) {
  M44 m;
  space_to_current(x, space, m);
  return m.inverse();
}
template <int MODE, int FORM>  // FORM 0: (to, p) 1: (from, to, p) 2: (m, p) 3: (from, m, p)
void k_transform(Exec& x, const Instruction& in) {
  View d = view(x, in.args[0]);
  // strings are uniform in practice: resolve the matrix once from point 0's names
  M44 m;
  int pidx;
  if (FORM == 0) {
    m = to_space(x, sval(x, in.args[1]));
    pidx = 2;
  } else if (FORM == 1) {
    M44 from;
    space_to_current(x, sval(x, in.args[1]), from);
    m = from * to_space(x, sval(x, in.args[2]));
    pidx = 3;
  } else if (FORM == 2) {
    pidx = 2;
  } else {
    space_to_current(x, sval(x, in.args[1]), m);
    pidx = 3;
  }
  View p = view(x, in.args[pidx]);
  if (FORM == 2 || FORM == 3) {
    View mv = view(x, in.args[pidx - 1]);
    M44 pre = m;
    for_points(x, d.vs != 0, [&](int i) {
      M44 mm = FORM == 3 ? pre * mv.m(i) : mv.m(i);
      d.set_t(i, apply(MODE, mm, p.t(i)));
    });
    return;
  }
  if (MODE == 2) {
    M44 nt = m.inverse().transposed();
    for_points(x, d.vs != 0, [&](int i) {
      V3 r;
      nt.multDirMatrix(p.t(i), r);
      d.set_t(i, r);
    });
  } else {
    for_points(x, d.vs != 0, [&](int i) { d.set_t(i, apply(MODE, m, p.t(i))); });
  }
}

void k_depth(Exec& x, const Instruction& in) {
  float n = 0.1f, f = 10000.0f;
  if (x.ctx->services) x.ctx->services->clipping(n, f);
  float range = f - n;
  pointwise(x, in, [&](int i, View* v) {
    float z = v[1].t(i).z;
    v[0].fr(i) = range != 0.0f ? (z - n) / range : 0.0f;
  });
}

// colour
void k_comp_c(Exec& x, const Instruction& in) {
  pointwise(x, in, [&](int i, View* v) {
    float fi = v[2].f(i);
    int k = static_cast<int>(std::floor(fi));
    if (k < 0 || k > 2) {
      ++x.faults[in.args[0]].domain;
      k = k < 0 ? 0 : 2;
    }
    v[0].fr(i) = v[1].f(i, k);
  });
}
void k_setcomp_c(Exec& x, const Instruction& in) {
  View d = view(x, in.args[0]), ix = view(x, in.args[1]), val = view(x, in.args[2]);
  for_points(x, d.vs != 0, [&](int i) {
    int k = static_cast<int>(std::floor(ix.f(i)));
    if (k < 0 || k > 2) {
      ++x.faults[in.args[0]].domain;
      return;
    }
    d.fr(i, k) = val.f(i);
  });
}
template <bool FROM>
void k_ctransform(Exec& x, const Instruction& in) {
  auto from = lib::ColorSpace::Rgb;
  std::string tname = sval(x, in.args[FROM ? 2 : 1]);
  if (FROM) {
    auto f = lib::color_space_from_name(sval(x, in.args[1]));
    if (!f) report_once(x, "unknown color space '" + sval(x, in.args[1]) + "'");
    else from = *f;
  }
  auto to = lib::color_space_from_name(tname);
  if (!to) report_once(x, "unknown color space '" + tname + "'");
  lib::ColorSpace t = to ? *to : lib::ColorSpace::Rgb;
  View d = view(x, in.args[0]), c = view(x, in.args[FROM ? 3 : 2]);
  for_points(x, d.vs != 0, [&](int i) { d.set_t(i, lib::ctransform(from, t, c.t(i))); });
}

// matrix
void k_comp_m(Exec& x, const Instruction& in) {
  pointwise(x, in, [&](int i, View* v) {
    float r = 0.0f;
    if (!lib::matrix_comp(v[1].m(i), v[2].f(i), v[3].f(i), &r)) ++x.faults[in.args[0]].domain;
    v[0].fr(i) = r;
  });
}
void k_setcomp_m(Exec& x, const Instruction& in) {
  View m = view(x, in.args[0]), r = view(x, in.args[1]), c = view(x, in.args[2]), val = view(x, in.args[3]);
  for_points(x, m.vs != 0, [&](int i) {
    M44 mm = m.m(i);
    if (!lib::matrix_setcomp(mm, r.f(i), c.f(i), val.f(i))) ++x.faults[in.args[0]].domain;
    m.set_m(i, mm);
  });
}
void k_determinant(Exec& x, const Instruction& in) {
  pointwise(x, in, [](int i, View* v) { v[0].fr(i) = lib::determinant(v[1].m(i)); });
}
void k_translate(Exec& x, const Instruction& in) {
  pointwise(x, in, [](int i, View* v) { v[0].set_m(i, lib::sl_translate(v[1].m(i), v[2].t(i))); });
}
void k_rotate_m(Exec& x, const Instruction& in) {
  pointwise(x, in, [](int i, View* v) { v[0].set_m(i, lib::sl_rotate(v[1].m(i), v[2].f(i), v[3].t(i))); });
}
void k_scale(Exec& x, const Instruction& in) {
  pointwise(x, in, [](int i, View* v) { v[0].set_m(i, lib::sl_scale(v[1].m(i), v[2].t(i))); });
}

}  // namespace

void register_geom_builtins() {
  for (const char* t : {"p", "v", "n"}) {
    std::string T(t);
    register_builtin("xcomp_f" + T, &k_xcomp<0>);
    register_builtin("ycomp_f" + T, &k_xcomp<1>);
    register_builtin("zcomp_f" + T, &k_xcomp<2>);
    register_builtin("setxcomp_xO" + T + "f", &k_setxcomp<0>);
    register_builtin("setycomp_xO" + T + "f", &k_setxcomp<1>);
    register_builtin("setzcomp_xO" + T + "f", &k_setxcomp<2>);
  }
  register_builtin("length_fv", &k_length);
  register_builtin("normalize_vv", &k_normalize);
  register_builtin("distance_fpp", &k_distance);
  register_builtin("ptlined_fppp", &k_ptlined);
  register_builtin("rotate_ppfpp", &k_rotate_p);
  register_builtin("area_fp", &k_area);
  register_builtin("faceforward_vvv", &k_faceforward);
  register_builtin("faceforward_vvvv", &k_faceforward);
  register_builtin("reflect_vvv", &k_reflect);
  register_builtin("refract_vvvf", &k_refract);
  register_builtin("fresnel_xvvfOfOf", &k_fresnel);
  register_builtin("fresnel_xvvfOfOfOvOv", &k_fresnel);
  register_builtin("transform_psp", &k_transform<0, 0>);
  register_builtin("transform_pssp", &k_transform<0, 1>);
  register_builtin("transform_pmp", &k_transform<0, 2>);
  register_builtin("transform_psmp", &k_transform<0, 3>);
  register_builtin("vtransform_vsv", &k_transform<1, 0>);
  register_builtin("vtransform_vssv", &k_transform<1, 1>);
  register_builtin("vtransform_vmv", &k_transform<1, 2>);
  register_builtin("vtransform_vsmv", &k_transform<1, 3>);
  register_builtin("ntransform_nsn", &k_transform<2, 0>);
  register_builtin("ntransform_nssn", &k_transform<2, 1>);
  register_builtin("ntransform_nmn", &k_transform<2, 2>);
  register_builtin("ntransform_nsmn", &k_transform<2, 3>);
  register_builtin("depth_fp", &k_depth);
  register_builtin("calculatenormal_pp", &k_calculatenormal);
  for (const char* t : {"c", "p", "v", "n"}) {
    std::string T(t);
    register_builtin("comp_f" + T + "f", &k_comp_c);
    register_builtin("setcomp_xO" + T + "ff", &k_setcomp_c);
  }
  register_builtin("ctransform_csc", &k_ctransform<false>);
  register_builtin("ctransform_cssc", &k_ctransform<true>);
  register_builtin("comp_fmff", &k_comp_m);
  register_builtin("setcomp_xOmfff", &k_setcomp_m);
  register_builtin("determinant_fm", &k_determinant);
  register_builtin("translate_mmv", &k_translate);
  register_builtin("rotate_mmfv", &k_rotate_m);
  register_builtin("scale_mmp", &k_scale);
}

}  // namespace slander::detail
