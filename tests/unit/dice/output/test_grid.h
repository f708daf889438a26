// Hand-made raster-space grids for the hider tests: owns the SoA arrays and hands out a
// dice::MicroGrid view of them.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "dice/output/micro_grid.h"

namespace dice_test {

struct OwnedGrid {
  int nu = 0, nv = 0;
  std::vector<float> x, y, z;
  std::array<std::vector<float>, 3> ci, oi;
  std::uint32_t id = 1;
  bool matte = false;
  bool flat = false;
  std::vector<std::string> aov_names;
  std::vector<int> aov_components;
  std::vector<std::array<std::vector<float>, 3>> aov_data;
  std::vector<dice::MicroGridAov> aov_views;

  size_t count() const { return size_t(nu) * size_t(nv); }

  // Vertex (u,v) at index v*nu+u on the rectangle [x0,x1]x[y0,y1] at depth depth, with the
  // given (unpremultiplied) colour and opacity; Ci is stored premultiplied.
  static OwnedGrid rect(float x0, float y0, float x1, float y1, float depth, int nu, int nv,
                        std::array<float, 3> colour, std::array<float, 3> opacity,
                        std::uint32_t id = 1) {
    OwnedGrid g;
    g.nu = nu;
    g.nv = nv;
    g.id = id;
    for (int v = 0; v < nv; ++v)
      for (int u = 0; u < nu; ++u) {
        g.x.push_back(x0 + (x1 - x0) * float(u) / float(nu - 1));
        g.y.push_back(y0 + (y1 - y0) * float(v) / float(nv - 1));
        g.z.push_back(depth);
        for (int c = 0; c < 3; ++c) {
          g.ci[size_t(c)].push_back(colour[size_t(c)] * opacity[size_t(c)]);
          g.oi[size_t(c)].push_back(opacity[size_t(c)]);
        }
      }
    return g;
  }

  void add_aov(const std::string& name, int comps, const std::vector<std::array<float, 3>>& values) {
    aov_names.push_back(name);
    aov_components.push_back(comps);
    std::array<std::vector<float>, 3> d;
    for (const auto& v : values)
      for (int c = 0; c < 3; ++c) d[size_t(c)].push_back(v[size_t(c)]);
    aov_data.push_back(d);
  }

  dice::MicroGrid view() {
    dice::MicroGrid m;
    m.nu = nu;
    m.nv = nv;
    m.x = x.data();
    m.y = y.data();
    m.z = z.data();
    for (int c = 0; c < 3; ++c) {
      m.ci[c] = ci[size_t(c)].data();
      m.oi[c] = oi[size_t(c)].data();
    }
    aov_views.clear();
    for (size_t k = 0; k < aov_names.size(); ++k) {
      dice::MicroGridAov a;
      a.name = aov_names[k];
      a.components = aov_components[k];
      for (int c = 0; c < 3; ++c) a.data[c] = aov_data[k][size_t(c)].data();
      aov_views.push_back(a);
    }
    m.aovs = aov_views;
    m.object_id = id;
    m.matte = matte;
    m.flat = flat;
    return m;
  }
};

}  // namespace dice_test
