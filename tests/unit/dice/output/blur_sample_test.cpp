// The hider's motion-blur, depth-of-field and CSG sampling, against exact per-sample answers:
// sample times and lens points are stratified and deterministic, a moving or defocused
// micropolygon covers exactly the samples whose position falls inside it at that sample's time
// and lens point, and solids are resolved per sample through the CSG tree.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "dice/output/csg.h"
#include "dice/output/sample_buffer.h"
#include "test_grid.h"

using dice::HiderOptions;
using dice::SampleBuffer;
using dice_test::OwnedGrid;

namespace {

HiderOptions options(int xs, int ys) {
  HiderOptions o;
  o.xres = 64;
  o.yres = 64;
  o.xsamples = xs;
  o.ysamples = ys;
  o.filter = {dice::FilterType::box, 1.0f, 1.0f};
  return o;
}

// A rectangle grid whose vertices move by (dx, dy) between times 0 and 1.
struct MovingRect {
  OwnedGrid g;
  std::vector<float> times{0.0f, 1.0f}, tx, ty, tz;
  MovingRect(float x0, float y0, float x1, float y1, float dx, float dy, float z) {
    g = OwnedGrid::rect(x0, y0, x1, y1, z, 3, 3, {1, 1, 1}, {1, 1, 1});
    for (int k = 0; k < 2; ++k)
      for (size_t i = 0; i < g.count(); ++i) {
        tx.push_back(g.x[i] + dx * float(k));
        ty.push_back(g.y[i] + dy * float(k));
        tz.push_back(g.z[i]);
      }
  }
  dice::MicroGrid view() {
    dice::MicroGrid m = g.view();
    m.ntimes = 2;
    m.times = times.data();
    m.tx = tx.data(), m.ty = ty.data(), m.tz = tz.data();
    return m;
  }
};

}  // namespace

TEST(DiceBlur, SampleTimesAreStratifiedPerPixelAndDeterministic) {
  HiderOptions o = options(4, 4);
  o.shutter_open = 2.0f, o.shutter_close = 4.0f;
  SampleBuffer a(o, {}), b(o, {});
  a.reset({0, 0, 8, 8});
  b.reset({4, 4, 12, 12});  // another bucket sharing pixels (4..7, 4..7)
  for (int py = 4; py < 8; ++py)
    for (int px = 4; px < 8; ++px) {
      std::vector<int> strata;
      for (int k = 0; k < 16; ++k) {
        const float t = a.sample_time(px, py, k);
        EXPECT_GE(t, 2.0f);
        EXPECT_LE(t, 4.0f);
        EXPECT_EQ(t, b.sample_time(px, py, k));
        strata.push_back(std::min(15, int((t - 2.0f) / 2.0f * 16.0f)));
      }
      std::sort(strata.begin(), strata.end());
      for (int k = 0; k < 16; ++k) EXPECT_EQ(strata[size_t(k)], k) << "pixel " << px << "," << py;
    }
}

TEST(DiceBlur, LensPointsFillTheDiskOnePerStratum) {
  HiderOptions o = options(4, 4);
  o.dof_kx = o.dof_ky = 10.0f;
  o.dof_inv_focus = 0.5f;
  SampleBuffer a(o, {});
  a.reset({0, 0, 8, 8});
  for (int py = 0; py < 8; ++py)
    for (int px = 0; px < 8; ++px) {
      std::vector<int> strata;
      for (int k = 0; k < 16; ++k) {
        const float u = a.sample_lens_u(px, py, k), v = a.sample_lens_v(px, py, k);
        const float r2 = u * u + v * v;
        EXPECT_LE(r2, 1.0f + 1e-5f);
        // Polar strata: 4 rings of equal area (r^2) by 4 quadrants.
        double phi = std::atan2(double(v), double(u));
        if (phi < 0) phi += 2 * M_PI;
        const int ring = std::min(3, int(r2 * 4.0f)), sector = std::min(3, int(phi / (M_PI / 2)));
        strata.push_back(sector * 4 + ring);
      }
      std::sort(strata.begin(), strata.end());
      for (int k = 0; k < 16; ++k) EXPECT_EQ(strata[size_t(k)], k);
    }
}

TEST(DiceBlur, MovingRectCoversExactlyTheSamplesInsideItAtTheirTime) {
  HiderOptions o = options(4, 4);
  o.shutter_open = 0.0f, o.shutter_close = 1.0f;
  SampleBuffer sb(o, {});
  sb.reset({0, 0, 32, 16});
  MovingRect r(2.3f, 3.1f, 9.7f, 11.4f, 13.0f, 2.5f, 1.0f);
  sb.insert(r.view());
  int covered = 0;
  for (int py = 0; py < 16; ++py)
    for (int px = 0; px < 32; ++px)
      for (int k = 0; k < 16; ++k) {
        const float t = sb.sample_time(px, py, k);
        const float sx = sb.sample_x(px, py, k), sy = sb.sample_y(px, py, k);
        const float x0 = 2.3f + 13.0f * t, x1 = 9.7f + 13.0f * t;
        const float y0 = 3.1f + 2.5f * t, y1 = 11.4f + 2.5f * t;
        // Skip samples within float rounding of an edge.
        const float margin = 1e-3f;
        if (std::fabs(sx - x0) < margin || std::fabs(sx - x1) < margin ||
            std::fabs(sy - y0) < margin || std::fabs(sy - y1) < margin)
          continue;
        const bool inside = sx > x0 && sx < x1 && sy > y0 && sy < y1;
        const bool hit = sb.sample_value(px, py, k).a > 0.5f;
        EXPECT_EQ(hit, inside) << px << "," << py << " k " << k << " t " << t;
        covered += hit;
      }
  EXPECT_GT(covered, 500);
}

TEST(DiceBlur, ThreeMotionSamplesFollowTheBentPath) {
  // Times 0, 0.5, 1: the rect goes right 10 and up 6 by mid-shutter, then right and back down.
  HiderOptions o = options(4, 4);
  o.shutter_open = 0.0f, o.shutter_close = 1.0f;
  SampleBuffer sb(o, {});
  sb.reset({0, 0, 32, 32});
  OwnedGrid g = OwnedGrid::rect(2, 20, 6, 24, 1.0f, 2, 2, {1, 1, 1}, {1, 1, 1});
  std::vector<float> times{0.0f, 0.5f, 1.0f}, tx, ty, tz;
  const float ox[3] = {0, 10, 20}, oy[3] = {0, -6, 0};
  for (int k = 0; k < 3; ++k)
    for (size_t i = 0; i < g.count(); ++i) {
      tx.push_back(g.x[i] + ox[k]);
      ty.push_back(g.y[i] + oy[k]);
      tz.push_back(1.0f);
    }
  dice::MicroGrid m = g.view();
  m.ntimes = 3, m.times = times.data(), m.tx = tx.data(), m.ty = ty.data(), m.tz = tz.data();
  sb.insert(m);
  for (int py = 0; py < 32; ++py)
    for (int px = 0; px < 32; ++px)
      for (int k = 0; k < 16; ++k) {
        const float t = sb.sample_time(px, py, k);
        const int seg = t < 0.5f ? 0 : 1;
        const float f = (t - 0.5f * float(seg)) / 0.5f;
        const float dx = ox[seg] + (ox[seg + 1] - ox[seg]) * f;
        const float dy = oy[seg] + (oy[seg + 1] - oy[seg]) * f;
        const float sx = sb.sample_x(px, py, k) - dx, sy = sb.sample_y(px, py, k) - dy;
        if (std::fabs(sx - 2) < 1e-3f || std::fabs(sx - 6) < 1e-3f || std::fabs(sy - 20) < 1e-3f ||
            std::fabs(sy - 24) < 1e-3f)
          continue;
        const bool inside = sx > 2 && sx < 6 && sy > 20 && sy < 24;
        EXPECT_EQ(sb.sample_value(px, py, k).a > 0.5f, inside) << px << "," << py << " t " << t;
      }
}

TEST(DiceBlur, StaticGridUnderOpenShutterIsSharp) {
  HiderOptions o = options(4, 4);
  o.shutter_open = 0.0f, o.shutter_close = 1.0f;
  SampleBuffer sb(o, {});
  sb.reset({0, 0, 16, 16});
  OwnedGrid g = OwnedGrid::rect(4, 4, 12, 12, 1.0f, 3, 3, {1, 1, 1}, {1, 1, 1});
  sb.insert(g.view());
  dice::PixelBlock block;
  sb.resolve(block);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x)
      EXPECT_FLOAT_EQ(block.a[block.index(x, y)], (x >= 4 && x < 12 && y >= 4 && y < 12) ? 1.0f : 0.0f);
}

TEST(DiceBlur, LensShiftsEachSampleByItsCircleOfConfusion) {
  // A rect at depth 4 with the focus at 2: every vertex is seen shifted by
  // (kx lu, ky lv) (1/2 - 1/4); a sample is covered iff it lies in the shifted rect.
  HiderOptions o = options(4, 4);
  o.dof_kx = 12.0f, o.dof_ky = -12.0f, o.dof_inv_focus = 0.5f;
  SampleBuffer sb(o, {});
  sb.reset({0, 0, 32, 32});
  OwnedGrid g = OwnedGrid::rect(8.2f, 9.1f, 20.6f, 22.3f, 4.0f, 3, 3, {1, 1, 1}, {1, 1, 1});
  sb.insert(g.view());
  int covered = 0, partial = 0;
  for (int py = 0; py < 32; ++py)
    for (int px = 0; px < 32; ++px)
      for (int k = 0; k < 16; ++k) {
        const float d = 0.5f - 0.25f;
        const float sx = sb.sample_x(px, py, k) - 12.0f * sb.sample_lens_u(px, py, k) * d;
        const float sy = sb.sample_y(px, py, k) + 12.0f * sb.sample_lens_v(px, py, k) * d;
        if (std::fabs(sx - 8.2f) < 1e-3f || std::fabs(sx - 20.6f) < 1e-3f ||
            std::fabs(sy - 9.1f) < 1e-3f || std::fabs(sy - 22.3f) < 1e-3f)
          continue;
        const bool inside = sx > 8.2f && sx < 20.6f && sy > 9.1f && sy < 22.3f;
        const bool hit = sb.sample_value(px, py, k).a > 0.5f;
        EXPECT_EQ(hit, inside) << px << "," << py << " k " << k;
        covered += hit;
        partial += hit != (sb.sample_x(px, py, k) > 8.2f && sb.sample_x(px, py, k) < 20.6f &&
                           sb.sample_y(px, py, k) > 9.1f && sb.sample_y(px, py, k) < 22.3f);
      }
  EXPECT_GT(covered, 1000);
  EXPECT_GT(partial, 50);  // the lens really moved the rect for some samples
}

TEST(DiceBlur, FocalPlaneIsSharp) {
  HiderOptions o = options(4, 4);
  o.dof_kx = 30.0f, o.dof_ky = -30.0f, o.dof_inv_focus = 0.25f;
  SampleBuffer sb(o, {});
  sb.reset({0, 0, 16, 16});
  OwnedGrid g = OwnedGrid::rect(4, 4, 12, 12, 4.0f, 3, 3, {1, 1, 1}, {1, 1, 1});
  sb.insert(g.view());
  dice::PixelBlock block;
  sb.resolve(block);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x)
      EXPECT_FLOAT_EQ(block.a[block.index(x, y)], (x >= 4 && x < 12 && y >= 4 && y < 12) ? 1.0f : 0.0f);
}

TEST(DiceCsg, TreeOperations) {
  dice::CsgTree t;
  const int u = t.add(dice::CsgOp::Union, -1);
  const int a = t.add(dice::CsgOp::Primitive, u);
  const int d = t.add(dice::CsgOp::Difference, u);
  const int b = t.add(dice::CsgOp::Primitive, d);
  const int c = t.add(dice::CsgOp::Primitive, d);
  const int i = t.add(dice::CsgOp::Intersection, -1);
  const int e = t.add(dice::CsgOp::Primitive, i);
  const int f = t.add(dice::CsgOp::Primitive, i);
  EXPECT_EQ(t.nodes()[size_t(c)].root, u);
  EXPECT_EQ(t.nodes()[size_t(f)].root, i);
  std::vector<std::uint8_t> p(t.size(), 0);
  EXPECT_FALSE(t.inside(u, p));
  p[size_t(b)] = 1;
  EXPECT_TRUE(t.inside(u, p));   // b - c with only b
  p[size_t(c)] = 1;
  EXPECT_FALSE(t.inside(u, p));  // b - c inside c
  p[size_t(a)] = 1;
  EXPECT_TRUE(t.inside(u, p));   // a ∪ ...
  p[size_t(e)] = 1;
  EXPECT_FALSE(t.inside(i, p));
  p[size_t(f)] = 1;
  EXPECT_TRUE(t.inside(i, p));
}

namespace {
// A slab solid along z: front face at z0 and back face at z1, both covering the whole bucket.
void add_slab(SampleBuffer& sb, int node, float z0, float z1, std::array<float, 3> colour,
              std::uint32_t id) {
  for (float z : {z0, z1}) {
    OwnedGrid g = OwnedGrid::rect(0, 0, 8, 8, z, 2, 2, colour, {1, 1, 1}, id);
    dice::MicroGrid m = g.view();
    m.csg_node = node;
    sb.insert(m);
  }
}
}  // namespace

TEST(DiceCsg, PerSampleResolution) {
  // A = [1, 3], B = [2, 4] along the view. Visible surfaces: union A front (1), intersection B
  // front (2), A - B the A front (1), B - A the A back (3) in A's colour.
  struct Case {
    dice::CsgOp op;
    bool b_first;
    float depth;
    float red;
  } cases[] = {{dice::CsgOp::Union, false, 1, 1},
               {dice::CsgOp::Intersection, false, 2, 0},
               {dice::CsgOp::Difference, false, 1, 1},
               {dice::CsgOp::Difference, true, 3, 1}};
  for (const Case& c : cases) {
    auto tree = std::make_shared<dice::CsgTree>();
    const int root = tree->add(c.op, -1);
    const int first = tree->add(dice::CsgOp::Primitive, root);
    const int second = tree->add(dice::CsgOp::Primitive, root);
    const int a = c.b_first ? second : first, b = c.b_first ? first : second;
    HiderOptions o = options(2, 2);
    o.csg = tree;
    SampleBuffer sb(o, {});
    sb.reset({0, 0, 8, 8});
    add_slab(sb, a, 1, 3, {1, 0, 0}, 1);  // A red
    add_slab(sb, b, 2, 4, {0, 0, 1}, 2);  // B blue
    for (int k = 0; k < 4; ++k) {
      const auto v = sb.sample_value(3, 3, k);
      EXPECT_FLOAT_EQ(v.z, c.depth) << int(c.op) << " " << c.b_first;
      EXPECT_FLOAT_EQ(v.r, c.red);
      EXPECT_FLOAT_EQ(v.a, 1.0f);
    }
  }
  // An ordinary opaque surface in front hides a solid; one behind is hidden by it.
  auto tree = std::make_shared<dice::CsgTree>();
  const int root = tree->add(dice::CsgOp::Intersection, -1);
  const int a = tree->add(dice::CsgOp::Primitive, root);
  const int b = tree->add(dice::CsgOp::Primitive, root);
  HiderOptions o = options(2, 2);
  o.csg = tree;
  SampleBuffer sb(o, {});
  sb.reset({0, 0, 8, 8});
  add_slab(sb, a, 1, 3, {1, 0, 0}, 1);
  add_slab(sb, b, 2, 4, {0, 0, 1}, 2);
  OwnedGrid wall = OwnedGrid::rect(0, 0, 4, 8, 2.5f, 2, 2, {0, 1, 0}, {1, 1, 1}, 3);
  sb.insert(wall.view());
  OwnedGrid front = OwnedGrid::rect(4, 0, 8, 8, 1.5f, 2, 2, {1, 1, 1}, {1, 1, 1}, 4);
  sb.insert(front.view());
  EXPECT_FLOAT_EQ(sb.sample_value(1, 1, 0).z, 2.0f);  // intersection in front of the wall
  EXPECT_FLOAT_EQ(sb.sample_value(1, 1, 0).b, 1.0f);
  EXPECT_FLOAT_EQ(sb.sample_value(6, 1, 0).z, 1.5f);  // the front plate hides the solid
  EXPECT_EQ(sb.sample_value(6, 1, 0).id, 4u);
}
