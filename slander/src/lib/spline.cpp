// spline(), smoothstep(), filterstep(). A spline is a chain of cubic segments, each evaluated as
// [u³ u² u 1] · B · [p0 p1 p2 p3]ᵀ with the RiBasis matrix B of its basis; the basis' step says
// how many knots consecutive segments advance. Batch forms locate the segment per point and read
// only the four knots it needs, so long knot arrays cost nothing extra.
#include "spline.h"

#include <cmath>
#include <string>

namespace slander::lib {
namespace {

struct Basis {
  float m[4][4];
  int step;
};

constexpr Basis kCatmullRom = {{{-0.5f, 1.5f, -1.5f, 0.5f},
                                {1.0f, -2.5f, 2.0f, -0.5f},
                                {-0.5f, 0.0f, 0.5f, 0.0f},
                                {0.0f, 1.0f, 0.0f, 0.0f}},
                               1};
constexpr Basis kBSpline = {{{-1.0f / 6, 3.0f / 6, -3.0f / 6, 1.0f / 6},
                             {3.0f / 6, -6.0f / 6, 3.0f / 6, 0.0f},
                             {-3.0f / 6, 0.0f, 3.0f / 6, 0.0f},
                             {1.0f / 6, 4.0f / 6, 1.0f / 6, 0.0f}},
                            1};
constexpr Basis kBezier = {{{-1.0f, 3.0f, -3.0f, 1.0f},
                            {3.0f, -6.0f, 3.0f, 0.0f},
                            {-3.0f, 3.0f, 0.0f, 0.0f},
                            {1.0f, 0.0f, 0.0f, 0.0f}},
                           3};
// Control order (P0, T0, P1, T1), as RiHermiteBasis.
constexpr Basis kHermite = {{{2.0f, 1.0f, -2.0f, 1.0f},
                             {-3.0f, -2.0f, 3.0f, -1.0f},
                             {0.0f, 1.0f, 0.0f, 0.0f},
                             {1.0f, 0.0f, 0.0f, 0.0f}},
                            2};
constexpr Basis kPower = {{{1.0f, 0.0f, 0.0f, 0.0f},
                           {0.0f, 1.0f, 0.0f, 0.0f},
                           {0.0f, 0.0f, 1.0f, 0.0f},
                           {0.0f, 0.0f, 0.0f, 1.0f}},
                          4};

const Basis& basis_of(SplineBasis b) {
  switch (b) {
    case SplineBasis::BSpline: return kBSpline;
    case SplineBasis::Bezier: return kBezier;
    case SplineBasis::Hermite: return kHermite;
    case SplineBasis::Power: return kPower;
    default: return kCatmullRom;
  }
}

int segment_count(SplineBasis b, int n) {
  switch (b) {
    case SplineBasis::CatmullRom:
    case SplineBasis::BSpline:
    case SplineBasis::Linear: return n - 3;
    case SplineBasis::Bezier: return (n - 1) / 3;
    case SplineBasis::Hermite: return (n - 2) / 2;
    case SplineBasis::Power: return n / 4;
  }
  return n - 3;
}

// Where t falls: first knot index of the segment and the local parameter.
struct Segment {
  int first;
  float u;
  bool linear;
};

Segment locate(SplineBasis b, float t, int nknots) {
  if (!(t >= 0.0f)) t = 0.0f;  // also maps NaN to 0
  if (t > 1.0f) t = 1.0f;
  const int nseg = segment_count(b, nknots);
  const float x = t * static_cast<float>(nseg);
  int seg = static_cast<int>(x);
  if (seg >= nseg) seg = nseg - 1;
  const float u = x - static_cast<float>(seg);
  if (b == SplineBasis::Linear) return {seg + 1, u, true};
  return {seg * basis_of(b).step, u, false};
}

// Weights of the four knots of a segment at local parameter u.
void weights(SplineBasis b, float u, float w[4]) {
  const Basis& B = basis_of(b);
  const float p[4] = {u * u * u, u * u, u, 1.0f};
  for (int k = 0; k < 4; ++k)
    w[k] = p[0] * B.m[0][k] + p[1] * B.m[1][k] + p[2] * B.m[2][k] + p[3] * B.m[3][k];
}

void report_bad_count(SplineBasis b, int nknots, const FaultSink& fault) {
  if (!fault) return;
  static constexpr const char* kRule[] = {"at least 4", "at least 4", "4, 7, 10, ... (3k+4)",
                                          "4, 6, 8, ... (2k+4)", "at least 4",
                                          "4, 8, 12, ... (4k+4)"};
  static constexpr const char* kName[] = {"catmull-rom", "bspline", "bezier",
                                          "hermite",     "linear",  "power"};
  const auto i = static_cast<int>(b);
  fault(std::string("spline: the ") + kName[i] + " basis needs " + kRule[i] + " knots, got " +
        std::to_string(nknots));
}

}  // namespace

std::optional<SplineBasis> spline_basis_from_name(std::string_view name) {
  if (name == "catmull-rom" || name == "catmullrom") return SplineBasis::CatmullRom;
  if (name == "bspline" || name == "b-spline") return SplineBasis::BSpline;
  if (name == "bezier") return SplineBasis::Bezier;
  if (name == "hermite") return SplineBasis::Hermite;
  if (name == "linear") return SplineBasis::Linear;
  if (name == "power") return SplineBasis::Power;
  return std::nullopt;
}

bool spline_knot_count_valid(SplineBasis basis, int n) {
  if (n < 4) return false;
  switch (basis) {
    case SplineBasis::Bezier: return (n - 4) % 3 == 0;
    case SplineBasis::Hermite: return (n - 4) % 2 == 0;
    case SplineBasis::Power: return n % 4 == 0;
    default: return true;
  }
}

float spline(SplineBasis basis, float t, const float* knots, int nknots,
             const FaultSink& fault) {
  if (!spline_knot_count_valid(basis, nknots)) {
    report_bad_count(basis, nknots, fault);
    return nknots >= 2 ? knots[1] : (nknots == 1 ? knots[0] : 0.0f);
  }
  const Segment s = locate(basis, t, nknots);
  if (s.linear) return knots[s.first] + s.u * (knots[s.first + 1] - knots[s.first]);
  float w[4];
  weights(basis, s.u, w);
  const float* p = knots + s.first;
  return w[0] * p[0] + w[1] * p[1] + w[2] * p[2] + w[3] * p[3];
}

Imath::V3f spline(SplineBasis basis, float t, const Imath::V3f* knots, int nknots,
                  const FaultSink& fault) {
  if (!spline_knot_count_valid(basis, nknots)) {
    report_bad_count(basis, nknots, fault);
    return nknots >= 2 ? knots[1] : (nknots == 1 ? knots[0] : Imath::V3f(0.0f));
  }
  const Segment s = locate(basis, t, nknots);
  if (s.linear) return knots[s.first] + s.u * (knots[s.first + 1] - knots[s.first]);
  float w[4];
  weights(basis, s.u, w);
  const Imath::V3f* p = knots + s.first;
  return w[0] * p[0] + w[1] * p[1] + w[2] * p[2] + w[3] * p[3];
}

bool spline_batch(SplineBasis basis, FloatArg t, const FloatArg* knots, int nknots, float* out,
                  int n, Mask mask, const FaultSink& fault) {
  if (!spline_knot_count_valid(basis, nknots)) {
    report_bad_count(basis, nknots, fault);
    for (int i = 0; i < n; ++i)
      if (active(mask, i)) out[i] = nknots >= 2 ? knots[1][i] : (nknots == 1 ? knots[0][i] : 0.0f);
    return false;
  }
  for (int i = 0; i < n; ++i) {
    if (!active(mask, i)) continue;
    const Segment s = locate(basis, t[i], nknots);
    const FloatArg* p = knots + s.first;
    if (s.linear) {
      const float a = p[0][i], b = p[1][i];
      out[i] = a + s.u * (b - a);
      continue;
    }
    float w[4];
    weights(basis, s.u, w);
    out[i] = w[0] * p[0][i] + w[1] * p[1][i] + w[2] * p[2][i] + w[3] * p[3][i];
  }
  return true;
}

bool spline_batch3(SplineBasis basis, FloatArg t, const TripleArg* knots, int nknots, float* ox,
                   float* oy, float* oz, int n, Mask mask, const FaultSink& fault) {
  if (!spline_knot_count_valid(basis, nknots)) {
    report_bad_count(basis, nknots, fault);
    for (int i = 0; i < n; ++i) {
      if (!active(mask, i)) continue;
      if (nknots == 0) {
        ox[i] = oy[i] = oz[i] = 0.0f;
        continue;
      }
      const TripleArg& k = knots[nknots >= 2 ? 1 : 0];
      const float x = k.x[i], y = k.y[i], z = k.z[i];
      ox[i] = x;
      oy[i] = y;
      oz[i] = z;
    }
    return false;
  }
  for (int i = 0; i < n; ++i) {
    if (!active(mask, i)) continue;
    const Segment s = locate(basis, t[i], nknots);
    const TripleArg* p = knots + s.first;
    float w[4] = {0.0f, 1.0f - s.u, s.u, 0.0f};
    int first = 0, count = 4;
    if (s.linear) {
      w[0] = 1.0f - s.u;
      w[1] = s.u;
      count = 2;
    } else {
      weights(basis, s.u, w);
    }
    float x = 0.0f, y = 0.0f, z = 0.0f;
    for (int k = first; k < count; ++k) {
      x += w[k] * p[k].x[i];
      y += w[k] * p[k].y[i];
      z += w[k] * p[k].z[i];
    }
    ox[i] = x;
    oy[i] = y;
    oz[i] = z;
  }
  return true;
}

float smoothstep(float edge0, float edge1, float x) {
  if (x < edge0) return 0.0f;
  if (x >= edge1) return 1.0f;
  const float t = (x - edge0) / (edge1 - edge0);
  return t * t * (3.0f - 2.0f * t);
}

std::optional<FilterKind> filter_kind_from_name(std::string_view name) {
  if (name == "box") return FilterKind::Box;
  if (name == "triangle") return FilterKind::Triangle;
  if (name == "catmull-rom" || name == "catmullrom") return FilterKind::CatmullRom;
  if (name == "gaussian") return FilterKind::Gaussian;
  return std::nullopt;
}

namespace {

// ∫ of the normalised kernel over [-1, x], x ∈ [-1, 1].
float filter_cdf(FilterKind filter, float x) {
  if (x <= -1.0f) return 0.0f;
  if (x >= 1.0f) return 1.0f;
  switch (filter) {
    case FilterKind::Box: return 0.5f * (x + 1.0f);
    case FilterKind::Triangle:
      return x < 0.0f ? 0.5f * (1.0f + x) * (1.0f + x) : 1.0f - 0.5f * (1.0f - x) * (1.0f - x);
    case FilterKind::Gaussian: {
      // RiGaussianFilter's exp(-2 r²) with r normalised to the half-width, truncated there.
      static const double kNorm = std::erf(std::sqrt(2.0));
      const double v = (std::erf(std::sqrt(2.0) * x) + kNorm) / (2.0 * kNorm);
      return static_cast<float>(v);
    }
    case FilterKind::CatmullRom: {
      // RiCatmullRomFilter's 1-D kernel over radius 2, mapped onto [-1,1]; G(r) = ∫₀ʳ k.
      const float r = 2.0f * std::fabs(x);
      float g;
      if (r <= 1.0f) {
        g = 0.375f * r * r * r * r - (5.0f / 6.0f) * r * r * r + r;
      } else {
        auto prim = [](float t) {
          return -0.125f * t * t * t * t + (5.0f / 6.0f) * t * t * t - 2.0f * t * t + 2.0f * t;
        };
        g = (0.375f - 5.0f / 6.0f + 1.0f) + prim(r) - prim(1.0f);
      }
      const float c = x < 0.0f ? 0.5f - g : 0.5f + g;
      return c < 0.0f ? 0.0f : (c > 1.0f ? 1.0f : c);
    }
  }
  return 0.5f * (x + 1.0f);
}

}  // namespace

float filterstep(float edge, float s1, float s2, FilterKind filter) {
  if (s2 < s1) std::swap(s1, s2);
  const float half = 0.5f * (s2 - s1);
  const float centre = 0.5f * (s1 + s2);
  if (!(half > 0.0f)) return centre < edge ? 0.0f : 1.0f;  // degenerate: plain step
  return 1.0f - filter_cdf(filter, (edge - centre) / half);
}

void filterstep_batch(FloatArg edge, FloatArg s1, FloatArg s2, FilterKind filter, float* out,
                      int n, Mask mask) {
  for (int i = 0; i < n; ++i)
    if (active(mask, i)) out[i] = filterstep(edge[i], s1[i], s2[i], filter);
}

}  // namespace slander::lib
