// Noise family: ranges, means, continuity, lattice zeros, cell constancy, periodicity, channel
// independence, batch == scalar, random() repeatability, and golden values that pin the exact
// functions so renders stay the same across platforms and versions.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "lib/noise.h"

namespace sl = slander::lib;
using Imath::V3f;

namespace {

// A deterministic scatter of points (no <random>, whose distributions differ by library).
struct Scatter {
  std::uint32_t state = 12345;
  float next(float lo, float hi) {
    state = state * 1664525U + 1013904223U;
    return lo + (hi - lo) * static_cast<float>(state >> 8) / 16777216.0f;
  }
};

template <typename F>
void stats(F f, int n, double* mean, double* var, float* lo, float* hi) {
  double s = 0, s2 = 0;
  *lo = 1e30f;
  *hi = -1e30f;
  for (int i = 0; i < n; ++i) {
    const float v = f(i);
    s += v;
    s2 += static_cast<double>(v) * v;
    *lo = std::min(*lo, v);
    *hi = std::max(*hi, v);
  }
  *mean = s / n;
  *var = s2 / n - *mean * *mean;
}

}  // namespace

TEST(SlanderLibNoise, RangeAndMeanInEveryDimension) {
  Scatter r;
  std::vector<float> xs(4 * 20000);
  for (float& x : xs) x = r.next(-50.0f, 50.0f);
  auto at = [&](int i, int d) { return xs[static_cast<size_t>(4 * i + d)]; };
  for (int dims = 1; dims <= 4; ++dims) {
    double mean, var;
    float lo, hi;
    stats(
        [&](int i) {
          switch (dims) {
            case 1: return sl::noise(at(i, 0));
            case 2: return sl::noise(at(i, 0), at(i, 1));
            case 3: return sl::noise(V3f(at(i, 0), at(i, 1), at(i, 2)));
            default: return sl::noise(V3f(at(i, 0), at(i, 1), at(i, 2)), at(i, 3));
          }
        },
        20000, &mean, &var, &lo, &hi);
    SCOPED_TRACE(dims);
    EXPECT_GE(lo, 0.0f);
    EXPECT_LE(hi, 1.0f);
    EXPECT_NEAR(mean, 0.5, 0.02);
    EXPECT_GT(std::sqrt(var), 0.04);  // it really varies
    EXPECT_LT(lo, 0.3f);               // and uses a good part of its range
    EXPECT_GT(hi, 0.7f);
  }
}

TEST(SlanderLibNoise, SignedNoiseIsZeroOnTheLatticeAndWithinUnitRange) {
  for (int i = -5; i <= 5; ++i) {
    const float x = static_cast<float>(i);
    EXPECT_EQ(sl::snoise(x), 0.0f);
    EXPECT_EQ(sl::snoise(x, x + 3.0f), 0.0f);
    EXPECT_EQ(sl::snoise(V3f(x, -x, 7.0f)), 0.0f);
    EXPECT_EQ(sl::snoise(V3f(x, 2.0f, 1.0f), -x), 0.0f);
    EXPECT_EQ(sl::noise(V3f(x, -x, 7.0f)), 0.5f);
  }
  Scatter r;
  for (int i = 0; i < 5000; ++i) {
    const V3f p(r.next(-9, 9), r.next(-9, 9), r.next(-9, 9));
    const float s = sl::snoise(p, r.next(-9, 9));
    EXPECT_GE(s, -1.0f);
    EXPECT_LE(s, 1.0f);
  }
}

TEST(SlanderLibNoise, SmallStepsGiveSmallChanges) {
  Scatter r;
  const float h = 1e-3f;
  for (int i = 0; i < 2000; ++i) {
    const V3f p(r.next(-20, 20), r.next(-20, 20), r.next(-20, 20));
    const float t = r.next(-20, 20);
    EXPECT_LT(std::fabs(sl::noise(p.x + h) - sl::noise(p.x)), 0.01f);
    EXPECT_LT(std::fabs(sl::noise(p.x, p.y + h) - sl::noise(p.x, p.y)), 0.01f);
    EXPECT_LT(std::fabs(sl::noise(p + V3f(h, h, h)) - sl::noise(p)), 0.01f);
    EXPECT_LT(std::fabs(sl::noise(p, t + h) - sl::noise(p, t)), 0.01f);
  }
  // Continuity across a cell boundary, approached from both sides.
  EXPECT_NEAR(sl::noise(V3f(2.0f - 1e-4f, 0.3f, 0.6f)), sl::noise(V3f(2.0f + 1e-4f, 0.3f, 0.6f)),
              2e-3f);
}

TEST(SlanderLibNoise, IsNotPeriodicWithoutAPeriod) {
  int same = 0;
  Scatter r;
  for (int i = 0; i < 200; ++i) {
    const V3f p(r.next(0, 10), r.next(0, 10), r.next(0, 10));
    if (sl::noise(p) == sl::noise(p + V3f(256.0f, 0.0f, 0.0f))) ++same;
    if (sl::noise(p.x) == sl::noise(p.x + 256.0f)) ++same;
  }
  EXPECT_LT(same, 3);
}

TEST(SlanderLibNoise, PeriodicNoiseRepeatsExactlyWithItsPeriod) {
  // Dyadic coordinates keep x and x + period exactly representable with equal fractions.
  for (int i = 0; i < 64; ++i) {
    const float x = -4.0f + 0.125f * static_cast<float>(i);
    const float y = 1.0f + 0.0625f * static_cast<float>(i);
    EXPECT_EQ(sl::pnoise(x, 3.0f), sl::pnoise(x + 3.0f, 3.0f));
    EXPECT_EQ(sl::pnoise(x, 5.0f), sl::pnoise(x - 10.0f, 5.0f));
    EXPECT_EQ(sl::pnoise(x, y, 4.0f, 2.0f), sl::pnoise(x + 4.0f, y - 2.0f, 4.0f, 2.0f));
    const V3f p(x, y, 0.25f * static_cast<float>(i % 7));
    const V3f per(2.0f, 3.0f, 4.0f);
    EXPECT_EQ(sl::pnoise(p, per), sl::pnoise(p + V3f(2.0f, -3.0f, 8.0f), per));
    EXPECT_EQ(sl::pnoise(p, y, per, 6.0f), sl::pnoise(p + V3f(0, 3, 0), y + 6.0f, per, 6.0f));
    EXPECT_EQ(sl::vpnoise(p, per), sl::vpnoise(p + V3f(4.0f, 0, 0), per));
  }
  // Non-integer periods round to the nearest integer.
  EXPECT_EQ(sl::pnoise(0.25f, 3.2f), sl::pnoise(3.25f, 3.2f));
  // Different periods wrap different lattice cells: x = 3.25 is cell 0 again only with period 3.
  EXPECT_NE(sl::pnoise(3.25f, 3.0f), sl::pnoise(3.25f, 4.0f));
}

TEST(SlanderLibNoise, CellNoiseIsConstantInsideACellAndUniform) {
  Scatter r;
  int different = 0;
  for (int i = 0; i < 500; ++i) {
    const V3f cell(std::floor(r.next(-50, 50)), std::floor(r.next(-50, 50)),
                   std::floor(r.next(-50, 50)));
    const float a = sl::cellnoise(cell + V3f(0.01f, 0.5f, 0.99f));
    const float b = sl::cellnoise(cell + V3f(0.98f, 0.0f, 0.37f));
    EXPECT_EQ(a, b);
    EXPECT_EQ(sl::cellnoise(cell.x + 0.1f), sl::cellnoise(cell.x + 0.9f));
    EXPECT_EQ(sl::cellnoise(cell.x + 0.1f, cell.y), sl::cellnoise(cell.x + 0.9f, cell.y + 0.5f));
    EXPECT_EQ(sl::cellnoise(cell, 2.5f), sl::cellnoise(cell + V3f(0.5f), 2.0f));
    if (sl::cellnoise(cell + V3f(1.5f, 0.5f, 0.5f)) != a) ++different;
  }
  EXPECT_GT(different, 495);
  double mean, var;
  float lo, hi;
  stats([&](int i) { return sl::cellnoise(static_cast<float>(i) + 0.5f); }, 20000, &mean, &var,
        &lo, &hi);
  EXPECT_GE(lo, 0.0f);
  EXPECT_LT(hi, 1.0f);
  EXPECT_NEAR(mean, 0.5, 0.01);
  EXPECT_NEAR(var, 1.0 / 12.0, 0.005);  // uniform on [0,1)
}

TEST(SlanderLibNoise, TripleChannelsAreDecorrelatedAndChannelZeroIsFloatNoise) {
  Scatter r;
  double sxy = 0, sx = 0, sy = 0, sxx = 0, syy = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const V3f p(r.next(-40, 40), r.next(-40, 40), r.next(-40, 40));
    const V3f c = sl::vnoise(p);
    EXPECT_EQ(c.x, sl::noise(p));
    sx += c.x;
    sy += c.y;
    sxy += c.x * c.y;
    sxx += c.x * c.x;
    syy += c.y * c.y;
  }
  const double cov = sxy / n - (sx / n) * (sy / n);
  const double corr = cov / std::sqrt((sxx / n - sx * sx / n / n) * (syy / n - sy * sy / n / n));
  EXPECT_LT(std::fabs(corr), 0.05);
  const V3f cc = sl::vcellnoise(V3f(3.5f, 1.5f, 2.5f));
  EXPECT_NE(cc.x, cc.y);
  EXPECT_NE(cc.y, cc.z);
}

TEST(SlanderLibNoise, BatchFormsMatchScalarFormsAndHonourTheMask) {
  const int n = 37;
  std::vector<float> x(n), y(n), z(n), w(n), out(n, -7.0f), ox(n), oy(n), oz(n);
  std::vector<std::uint8_t> mask(n);
  Scatter r;
  for (int i = 0; i < n; ++i) {
    x[i] = r.next(-5, 5);
    y[i] = r.next(-5, 5);
    z[i] = r.next(-5, 5);
    w[i] = r.next(-5, 5);
    mask[i] = i % 3 != 0;
  }
  const float period[4] = {3, 4, 5, 6};
  sl::NoiseCoords c{4, sl::FloatArg::varying(x.data()), sl::FloatArg::varying(y.data()),
                    sl::FloatArg::varying(z.data()), sl::FloatArg::varying(w.data())};
  sl::noise_batch(sl::NoiseKind::PNoise, c, period, out.data(), n, mask.data());
  for (int i = 0; i < n; ++i) {
    if (mask[i])
      EXPECT_EQ(out[i], sl::pnoise(V3f(x[i], y[i], z[i]), w[i], V3f(3, 4, 5), 6));
    else
      EXPECT_EQ(out[i], -7.0f);
  }
  c.dims = 2;
  const float uniform_y = 0.75f;
  c.y = sl::FloatArg::uniform(&uniform_y);
  sl::noise_batch(sl::NoiseKind::SNoise, c, nullptr, out.data(), n);
  for (int i = 0; i < n; ++i) EXPECT_EQ(out[i], sl::snoise(x[i], 0.75f));
  c.dims = 3;
  c.y = sl::FloatArg::varying(y.data());
  sl::noise_batch3(sl::NoiseKind::CellNoise, c, nullptr, ox.data(), oy.data(), oz.data(), n);
  for (int i = 0; i < n; ++i) {
    const V3f e = sl::vcellnoise(V3f(x[i], y[i], z[i]));
    EXPECT_EQ(V3f(ox[i], oy[i], oz[i]), e);
  }
  // Outputs may alias inputs.
  std::vector<float> ax = x, ay = y, az = z;
  c.x = sl::FloatArg::varying(ax.data());
  c.y = sl::FloatArg::varying(ay.data());
  c.z = sl::FloatArg::varying(az.data());
  sl::noise_batch3(sl::NoiseKind::Noise, c, nullptr, ax.data(), ay.data(), az.data(), n);
  for (int i = 0; i < n; ++i)
    EXPECT_EQ(V3f(ax[i], ay[i], az[i]), sl::vnoise(V3f(x[i], y[i], z[i])));
}

TEST(SlanderLibNoise, GoldenValuesPinTheFunctions) {
  // If one of these changes, every procedural texture rendered with Buffy changes.
  EXPECT_FLOAT_EQ(sl::noise(0.5f), 0.25f);
  EXPECT_FLOAT_EQ(sl::noise(1.25f, -3.5f), 0.420288086f);
  EXPECT_FLOAT_EQ(sl::noise(V3f(0.3f, 1.7f, -2.2f)), 0.533069849f);
  EXPECT_FLOAT_EQ(sl::noise(V3f(0.3f, 1.7f, -2.2f), 4.6f), 0.51576829f);
  EXPECT_FLOAT_EQ(sl::vnoise(V3f(10.1f, 20.2f, 30.3f)).z, 0.483632863f);
  EXPECT_FLOAT_EQ(sl::cellnoise(V3f(1.5f, 2.5f, 3.5f)), 0.570820153f);
  EXPECT_FLOAT_EQ(sl::pnoise(V3f(0.3f, 1.7f, -2.2f), V3f(4, 4, 4)), 0.516908467f);
  EXPECT_FLOAT_EQ(sl::random_float(42, 7, 3), 0.659691572f);
}

TEST(SlanderLibNoise, StrangeInputsGiveDefinedResults) {
  const float nan = std::nanf("");
  const float inf = INFINITY;
  for (float v : {nan, inf, -inf, 3e38f, -3e38f}) {
    const float a = sl::noise(V3f(v, 0.5f, v), v);
    EXPECT_GE(a, 0.0f);
    EXPECT_LE(a, 1.0f);
    const float c = sl::cellnoise(v);
    EXPECT_GE(c, 0.0f);
    EXPECT_LT(c, 1.0f);
    const float p = sl::pnoise(v, v);
    EXPECT_GE(p, 0.0f);
    EXPECT_LE(p, 1.0f);
  }
}

TEST(SlanderLibRandom, IsRepeatableUniformAndDependsOnEveryInput) {
  EXPECT_EQ(sl::random_float(9, 100, 2), sl::random_float(9, 100, 2));
  EXPECT_NE(sl::random_float(9, 100, 2), sl::random_float(9, 101, 2));
  EXPECT_NE(sl::random_float(9, 100, 2), sl::random_float(9, 100, 3));
  EXPECT_NE(sl::random_float(9, 100, 2), sl::random_float(10, 100, 2));
  EXPECT_NE(sl::random_float(9, 100, 2), sl::random_float(9 + (1ULL << 40), 100, 2));
  EXPECT_NE(sl::random_float(9, 100, 2, 0), sl::random_float(9, 100, 2, 1));
  std::vector<float> out(10000), ox(10000), oy(10000), oz(10000);
  sl::random_batch(77, 0, 5, out.data(), 10000);
  double mean = 0;
  for (int i = 0; i < 10000; ++i) {
    EXPECT_GE(out[i], 0.0f);
    EXPECT_LT(out[i], 1.0f);
    EXPECT_EQ(out[i], sl::random_float(77, static_cast<std::uint32_t>(i), 5));
    mean += out[i];
  }
  EXPECT_NEAR(mean / 10000, 0.5, 0.01);
  sl::random_batch3(77, 100, 5, ox.data(), oy.data(), oz.data(), 10);
  EXPECT_EQ(ox[0], out[100]);
  EXPECT_EQ(oy[3], sl::random_float(77, 103, 5, 1));
  EXPECT_EQ(oz[9], sl::random_float(77, 109, 5, 2));
}
