// Quadrics: diced points lie on the surface, normals point outwards, partial sweeps cover
// the requested parametric ranges, and bounds contain every diced point of any sub-range.
#include <gtest/gtest.h>

#include <cmath>

#include "test_util.h"

using namespace dice;
using detail::QuadricKind;
using detail::QuadricParams;

namespace {
QuadricParams make(QuadricKind k, float a, float b = 0, float c = 0, float d = 0,
                   float thetamax = 360) {
  QuadricParams q;
  q.kind = k, q.a = a, q.b = b, q.c = c, q.d = d, q.thetamax = thetamax;
  return q;
}
}  // namespace

TEST(DiceQuadric, SpherePointsOnSurfaceWithOutwardNormals) {
  auto prims = test::quadric(make(QuadricKind::Sphere, 2, -2, 2));
  Grid g = test::dice_at(*prims[0], 17, 9);
  for (size_t i = 0; i < g.size(); ++i) {
    V3 p = g.P.get(i);
    EXPECT_NEAR(p.length(), 2.0f, 1e-4f);
    if (g.v[i] > 0.01f && g.v[i] < 0.99f) {
      EXPECT_GT(g.Ng.get(i) ^ p, 0.0f) << i;
    }
  }
}

TEST(DiceQuadric, PartialSphereSweepCoversRange) {
  auto prims = test::quadric(make(QuadricKind::Sphere, 1, 0, 0.5f, 0, 90));
  Grid g = test::dice_at(*prims[0], 9, 5);
  float zmax = -1, zmin = 2;
  for (size_t i = 0; i < g.size(); ++i) {
    V3 p = g.P.get(i);
    EXPECT_GE(p.x, -1e-5f);
    EXPECT_GE(p.y, -1e-5f);
    zmin = std::min(zmin, p.z), zmax = std::max(zmax, p.z);
  }
  EXPECT_NEAR(zmin, 0.0f, 1e-5f);
  EXPECT_NEAR(zmax, 0.5f, 1e-5f);
  EXPECT_FLOAT_EQ(g.u.front(), 0.0f);
  EXPECT_FLOAT_EQ(g.u.back(), 1.0f);
  // Last column at θ = 90°: x = 0.
  EXPECT_NEAR(g.P.x[g.index(8, 2)], 0.0f, 1e-5f);
}

TEST(DiceQuadric, ImplicitEquationsHold) {
  struct Case {
    QuadricParams q;
    float (*f)(const V3&);
  };
  std::vector<Case> cases = {
      {make(QuadricKind::Cylinder, 1.5f, -1, 2),
       [](const V3& p) { return std::hypot(p.x, p.y) - 1.5f; }},
      {make(QuadricKind::Cone, 2, 1),  // height 2, radius 1: r = 1 - z/2
       [](const V3& p) { return std::hypot(p.x, p.y) - (1 - p.z / 2); }},
      {make(QuadricKind::Disk, 0.5f, 3), [](const V3& p) { return p.z - 0.5f; }},
      {make(QuadricKind::Paraboloid, 2, 0.5f, 4),  // r = 2 sqrt(z/4)
       [](const V3& p) { return std::hypot(p.x, p.y) - 2 * std::sqrt(p.z / 4); }},
      {make(QuadricKind::Torus, 3, 1, 0, 360),
       [](const V3& p) {
         float r = std::hypot(p.x, p.y) - 3;
         return std::sqrt(r * r + p.z * p.z) - 1;
       }},
  };
  for (auto& c : cases) {
    auto prims = test::quadric(c.q);
    Grid g = test::dice_at(*prims[0], 9, 9);
    for (size_t i = 0; i < g.size(); ++i) EXPECT_NEAR(c.f(g.P.get(i)), 0.0f, 1e-4f);
  }
}

TEST(DiceQuadric, HyperboloidRotatesItsLine) {
  QuadricParams q;
  q.kind = QuadricKind::Hyperboloid;
  q.p1 = V3(1, 0, 0), q.p2 = V3(0, 1, 1);
  auto prims = test::quadric(q);
  Grid g = test::dice_at(*prims[0], 9, 5);
  for (size_t i = 0; i < g.size(); ++i) {
    V3 line = q.p1 + (q.p2 - q.p1) * g.v[i];
    EXPECT_NEAR(std::hypot(g.P.x[i], g.P.y[i]), std::hypot(line.x, line.y), 1e-5f);
    EXPECT_NEAR(g.P.z[i], line.z, 1e-6f);
  }
}

TEST(DiceQuadric, DiskFacesPositiveZ) {
  auto prims = test::quadric(make(QuadricKind::Disk, 0, 1));
  Grid g = test::dice_at(*prims[0], 5, 5);
  for (size_t i = 0; i < g.size(); ++i) EXPECT_NEAR(g.Ng.z[i], 1.0f, 1e-4f) << i;
}

TEST(DiceQuadric, BoundsContainDicedPointsOfSubRanges) {
  std::vector<QuadricParams> qs = {make(QuadricKind::Sphere, 1, -1, 1, 0, 300),
                                   make(QuadricKind::Torus, 2, 0.5f, -90, 270, 270),
                                   make(QuadricKind::Cone, 1, 2, 0, 0, -200),
                                   make(QuadricKind::Paraboloid, 1, 0, 2)};
  QuadricParams h;
  h.kind = QuadricKind::Hyperboloid, h.p1 = V3(1, -1, -1), h.p2 = V3(1, 1, 1), h.thetamax = 360;
  qs.push_back(h);
  for (const auto& q : qs) {
    auto s = detail::make_quadric(q);
    for (float u0 : {0.0f, 0.3f, 0.7f})
      for (float v0 : {0.0f, 0.45f}) {
        float u1 = std::min(1.0f, u0 + 0.25f), v1 = v0 + 0.3f;
        Box3 b = s->bound(u0, u1, v0, v1);
        Grid g;
        g.P.resize(33), g.dPdu.resize(33), g.dPdv.resize(33);
        for (int j = 0; j <= 32; ++j) {
          float v = v0 + (v1 - v0) * float(j) / 32;
          std::vector<float> us(33);
          for (int i = 0; i <= 32; ++i) us[size_t(i)] = u0 + (u1 - u0) * float(i) / 32;
          s->eval_row(us.data(), 33, v, g, 0);
          for (int i = 0; i <= 32; ++i) EXPECT_TRUE(b.intersects(g.P.get(size_t(i))));
        }
      }
  }
}

TEST(DiceQuadric, TransformMovesToCameraSpace) {
  M44 m;
  m.setTranslation(V3(0, 0, 10));
  auto prims = test::quadric(make(QuadricKind::Sphere, 1, -1, 1), m);
  Box3 b = prims[0]->bound();
  EXPECT_NEAR(b.min.z, 9.0f, 1e-3f);
  EXPECT_NEAR(b.max.z, 11.0f, 1e-3f);
}
