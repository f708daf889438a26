// The seven quadrics of RISpec 3.2.1 §5.4 as Surfaces over (u, v) ∈ [0,1]²: u sweeps the angle
// θ = u·thetamax about z, v runs along the profile. Bounds are analytic for any sub-rectangle
// (profile extremes × the bound of an annular sector), so split pieces are bounded tightly.
//
// Parameters by kind (QuadricParams a..e):
//   Sphere      a=radius b=zmin c=zmax            Cone     a=height b=radius
//   Cylinder    a=radius b=zmin c=zmax            Disk     a=height b=radius
//   Paraboloid  a=rmax   b=zmin c=zmax            Torus    a=major b=minor c=phimin d=phimax
//   Hyperboloid p1, p2
#include <algorithm>
#include <cmath>

#include "surface.h"

namespace dice::detail {
namespace {

constexpr float kDeg = float(M_PI) / 180.0f;

// Range of center + radius·(cos a, sin a) over a ∈ [a0, a1] (radians).
void arc_range(float cr, float cz, float radius, float a0, float a1, float& rmin, float& rmax,
               float& zmin, float& zmax) {
  if (a1 < a0) std::swap(a0, a1);
  auto add = [&](float a) {
    float r = cr + radius * std::cos(a), z = cz + radius * std::sin(a);
    rmin = std::min(rmin, r), rmax = std::max(rmax, r);
    zmin = std::min(zmin, z), zmax = std::max(zmax, z);
  };
  rmin = zmin = 1e30f, rmax = zmax = -1e30f;
  add(a0), add(a1);
  float k0 = std::ceil(a0 / (0.5f * float(M_PI)));
  for (float k = k0; k * 0.5f * float(M_PI) <= a1 && k < k0 + 5; k += 1) add(k * 0.5f * float(M_PI));
}

// Bound of the annular sector r ∈ [rmin, rmax], angle ∈ [a0, a1] (radians), r >= 0.
void sector_bound(float rmin, float rmax, float a0, float a1, Box3& b, float zmin, float zmax) {
  if (a1 < a0) std::swap(a0, a1);
  rmin = std::max(0.0f, rmin);
  auto add = [&](float r, float a) {
    b.extendBy(V3(r * std::cos(a), r * std::sin(a), zmin));
    b.extendBy(V3(r * std::cos(a), r * std::sin(a), zmax));
  };
  if (a1 - a0 >= 2 * float(M_PI)) {
    b.extendBy(V3(-rmax, -rmax, zmin));
    b.extendBy(V3(rmax, rmax, zmax));
    return;
  }
  add(rmin, a0), add(rmin, a1), add(rmax, a0), add(rmax, a1);
  float q = 0.5f * float(M_PI);
  float k0 = std::ceil(a0 / q);
  for (float k = k0; k * q <= a1 && k < k0 + 5; k += 1) add(rmax, k * q);
}

class Quadric : public Surface {
 public:
  explicit Quadric(const QuadricParams& q) : q_(q) {
    theta_ = q.thetamax * kDeg;
    if (q.kind == QuadricKind::Sphere) {
      float r = q.a;
      float ar = std::fabs(r);
      float zmin = std::clamp(std::min(q.b, q.c), -ar, ar), zmax = std::clamp(std::max(q.b, q.c), -ar, ar);
      phi0_ = ar > 0 ? std::asin(zmin / ar) : 0;
      phi1_ = ar > 0 ? std::asin(zmax / ar) : 0;
    } else if (q.kind == QuadricKind::Torus) {
      phi0_ = q.c * kDeg, phi1_ = q.d * kDeg;
    }
  }

  // Profile at v: radius r, height z and their v-derivatives (hyperboloid handled apart).
  void profile(float v, float& r, float& z, float& dr, float& dz) const {
    switch (q_.kind) {
      case QuadricKind::Sphere: {
        float R = std::fabs(q_.a);
        float phi = phi0_ + v * (phi1_ - phi0_), dphi = phi1_ - phi0_;
        r = R * std::cos(phi), z = R * std::sin(phi);
        dr = -R * std::sin(phi) * dphi, dz = R * std::cos(phi) * dphi;
        if (q_.a < 0) r = -r, dr = -dr, z = -z, dz = -dz;
        return;
      }
      case QuadricKind::Cone:
        r = q_.b * (1 - v), z = q_.a * v, dr = -q_.b, dz = q_.a;
        return;
      case QuadricKind::Cylinder:
        r = q_.a, z = q_.b + v * (q_.c - q_.b), dr = 0, dz = q_.c - q_.b;
        return;
      case QuadricKind::Disk:
        r = q_.b * (1 - v), z = q_.a, dr = -q_.b, dz = 0;
        return;
      case QuadricKind::Paraboloid: {
        z = q_.b + v * (q_.c - q_.b), dz = q_.c - q_.b;
        float zm = q_.c != 0 ? q_.c : 1.0f;
        float ratio = std::max(0.0f, z / zm);
        r = q_.a * std::sqrt(ratio);
        dr = ratio > 1e-12f ? q_.a * 0.5f / std::sqrt(ratio) * dz / zm : 0.0f;
        return;
      }
      case QuadricKind::Torus: {
        float phi = phi0_ + v * (phi1_ - phi0_), dphi = phi1_ - phi0_;
        r = q_.a + q_.b * std::cos(phi), z = q_.b * std::sin(phi);
        dr = -q_.b * std::sin(phi) * dphi, dz = q_.b * std::cos(phi) * dphi;
        return;
      }
      case QuadricKind::Hyperboloid:
        r = z = dr = dz = 0;
        return;
    }
  }

  void eval_row(const float* us, int n, float v, Grid& g, size_t off) const override {
    if (q_.kind == QuadricKind::Hyperboloid) {
      V3 p = q_.p1 + (q_.p2 - q_.p1) * v, d = q_.p2 - q_.p1;
      for (int i = 0; i < n; ++i) {
        float th = us[i] * theta_, c = std::cos(th), s = std::sin(th);
        size_t k = off + size_t(i);
        float x = p.x * c - p.y * s, y = p.x * s + p.y * c;
        g.P.x[k] = x, g.P.y[k] = y, g.P.z[k] = p.z;
        g.dPdu.x[k] = -y * theta_, g.dPdu.y[k] = x * theta_, g.dPdu.z[k] = 0;
        g.dPdv.x[k] = d.x * c - d.y * s, g.dPdv.y[k] = d.x * s + d.y * c, g.dPdv.z[k] = d.z;
      }
      return;
    }
    float r = 0, z = 0, dr = 0, dz = 0;
    profile(v, r, z, dr, dz);
    for (int i = 0; i < n; ++i) {
      float th = us[i] * theta_, c = std::cos(th), s = std::sin(th);
      size_t k = off + size_t(i);
      g.P.x[k] = r * c, g.P.y[k] = r * s, g.P.z[k] = z;
      g.dPdu.x[k] = -r * s * theta_, g.dPdu.y[k] = r * c * theta_, g.dPdu.z[k] = 0;
      g.dPdv.x[k] = dr * c, g.dPdv.y[k] = dr * s, g.dPdv.z[k] = dz;
    }
  }

  Box3 bound(float u0, float u1, float v0, float v1) const override {
    float a0 = u0 * theta_, a1 = u1 * theta_;
    if (a1 < a0) std::swap(a0, a1);
    float rmin, rmax, zmin, zmax;
    Box3 b;
    switch (q_.kind) {
      case QuadricKind::Sphere: {
        float R = std::fabs(q_.a);
        arc_range(0, 0, R, phi0_ + v0 * (phi1_ - phi0_), phi0_ + v1 * (phi1_ - phi0_), rmin, rmax,
                  zmin, zmax);
        if (q_.a < 0) {
          // A negative radius mirrors the sphere through the origin.
          std::swap(zmin, zmax), zmin = -zmin, zmax = -zmax;
          a0 += float(M_PI), a1 += float(M_PI);
        }
        break;
      }
      case QuadricKind::Torus:
        arc_range(q_.a, 0, q_.b, phi0_ + v0 * (phi1_ - phi0_), phi0_ + v1 * (phi1_ - phi0_), rmin,
                  rmax, zmin, zmax);
        if (rmin < 0) {
          // The tube crosses the axis: bound by the full radius range.
          rmax = std::max(rmax, -rmin), rmin = 0, a0 = 0, a1 = 2 * float(M_PI);
        }
        break;
      case QuadricKind::Hyperboloid: {
        V3 pa = q_.p1 + (q_.p2 - q_.p1) * v0, pb = q_.p1 + (q_.p2 - q_.p1) * v1;
        zmin = std::min(pa.z, pb.z), zmax = std::max(pa.z, pb.z);
        float ra = std::hypot(pa.x, pa.y), rb = std::hypot(pb.x, pb.y);
        rmax = std::max(ra, rb);
        // Closest point of the xy segment to the axis.
        V2 A(pa.x, pa.y), B(pb.x, pb.y), D = B - A;
        float t = D.length2() > 0 ? std::clamp(-(A ^ D) / D.length2(), 0.0f, 1.0f) : 0.0f;
        rmin = (A + D * t).length();
        if (rmin < 1e-6f * std::max(1.0f, rmax)) {
          a0 = 0, a1 = 2 * float(M_PI);  // passes through the axis: any angle
        } else {
          float al0 = std::atan2(A.y, A.x), al1 = std::atan2(B.y, B.x);
          float dal = std::remainder(al1 - al0, 2 * float(M_PI));
          float lo = std::min(0.0f, dal), hi = std::max(0.0f, dal);
          a0 += al0 + lo, a1 += al0 + hi;
        }
        break;
      }
      default: {
        float r0 = 0, z0 = 0, r1 = 0, z1 = 0, d0 = 0, d1 = 0;
        profile(v0, r0, z0, d0, d1);
        profile(v1, r1, z1, d0, d1);
        rmin = std::min(r0, r1), rmax = std::max(r0, r1);
        zmin = std::min(z0, z1), zmax = std::max(z0, z1);
        if (rmin < 0) {  // negative radius: mirrored through the axis
          float m = std::max(std::fabs(rmin), std::fabs(rmax));
          rmin = 0, rmax = m, a0 = 0, a1 = 2 * float(M_PI);
        }
        break;
      }
    }
    sector_bound(rmin, rmax, a0, a1, b, zmin, zmax);
    // Pad by a relative epsilon so the bound stays conservative after rounding.
    V3 pad = (b.max - b.min) * 1e-5f + V3(1e-6f);
    b.min -= pad, b.max += pad;
    return b;
  }

 private:
  QuadricParams q_;
  float theta_ = 0;
  float phi0_ = 0, phi1_ = 0;
};

}  // namespace

std::unique_ptr<Surface> make_quadric(const QuadricParams& q) {
  return std::make_unique<Quadric>(q);
}

}  // namespace dice::detail
