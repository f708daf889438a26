// The hider's second sampler: micropolygons that move over the shutter interval (MicroGrid
// ntimes >= 2) or are seen through an open lens (depth of field). A micropolygon is bounded over
// every time sample and grown by its largest circle of confusion; each sample in that bound
// places the four vertices at its own time (linear between the two surrounding motion times) and
// lens point (shifted by the circle of confusion of each vertex's depth), and then runs the same
// exact coverage test as the static sampler on the bilinear patch of those corners
// (bilinear_quad.h: outline edge functions in double from float positions with the endpoints in
// canonical order and the same tie rule, or the inversion's roots where the patch folds).
// Neighbouring micropolygons compute their shared vertices with the same arithmetic, so they
// stay watertight at every time and lens point. Shading is not repeated: colours and opacities
// are the grid's (shaded once, at shutter open), interpolated bilinearly at the sample's (u, v).
#include <algorithm>
#include <cmath>

#include "dice/output/sample_buffer.h"
#include "bilinear_quad.h"
#include "sample_deposit.h"

namespace dice {

void SampleBuffer::insert_blurred(const MicroGrid& grid, const int* aov_map) {
  const bool moving = grid.ntimes >= 2 && grid.times && grid.tx && grid.ty && grid.tz;
  const int nt = moving ? grid.ntimes : 1;
  const size_t np = size_t(grid.nu) * size_t(grid.nv);
  const float* TX = moving ? grid.tx : grid.x;
  const float* TY = moving ? grid.ty : grid.y;
  const float* TZ = moving ? grid.tz : grid.z;
  const bool lens = options_.depth_of_field() && !slu_.empty();
  const float kx = options_.dof_kx, ky = options_.dof_ky, inv_focus = options_.dof_inv_focus;
  const bool timed = moving && !st_.empty();
  const float t_open = options_.shutter_open;
  const float t_span = options_.shutter_close - options_.shutter_open;
  const float rx0 = float(sample_pixels_.x0), ry0 = float(sample_pixels_.y0);
  const float rx1 = float(sample_pixels_.x1), ry1 = float(sample_pixels_.y1);
  const int spx0 = sample_pixels_.x0, spy0 = sample_pixels_.y0;
  const int spp = xs_ * ys_;
  auto to_pixel = [](float v, int lo, int hi) {
    return int(std::floor(std::clamp(v, float(lo), float(hi))));
  };
  const int nu = grid.nu;
  for (int v = 0; v + 1 < grid.nv; ++v) {
    for (int u = 0; u + 1 < nu; ++u) {
      if (grid.hidden && grid.hidden[v * (nu - 1) + u]) continue;
      const int i00 = v * nu + u, i10 = i00 + 1, i01 = i00 + nu, i11 = i01 + 1;
      const int idx[4] = {i00, i10, i11, i01};
      float bx0 = 1e30f, bx1 = -1e30f, by0 = 1e30f, by1 = -1e30f, zmin = 1e30f, zmax = -1e30f;
      float coc = 0.0f;  // largest |1/focus - 1/z| over the vertices and times
      bool bad = false;
      for (int k = 0; k < nt; ++k)
        for (int c = 0; c < 4; ++c) {
          const size_t at = size_t(k) * np + size_t(idx[c]);
          const float x = TX[at], y = TY[at], z = TZ[at];
          if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z) || z <= 0.0f) bad = true;
          bx0 = std::min(bx0, x), bx1 = std::max(bx1, x);
          by0 = std::min(by0, y), by1 = std::max(by1, y);
          zmin = std::min(zmin, z), zmax = std::max(zmax, z);
          if (lens && z > 0.0f) coc = std::max(coc, std::fabs(inv_focus - 1.0f / z));
        }
      if (lens && !bad) {
        bx0 -= std::fabs(kx) * coc, bx1 += std::fabs(kx) * coc;
        by0 -= std::fabs(ky) * coc, by1 += std::fabs(ky) * coc;
      }
      if (bx1 < rx0 || bx0 >= rx1 || by1 < ry0 || by0 >= ry1) continue;
      ++stats_.micropolygons;
      if (bad || zmax < options_.near_clip || zmin > options_.far_clip ||
          !(bx1 - bx0 < 1e7f && by1 - by0 < 1e7f)) {
        ++stats_.culled_micropolygons;
        continue;
      }
      // The motion segment (k0, k0 + 1) and blend f at time t (clamped to the motion times).
      auto segment = [&](float t, int& k0, float& f) {
        k0 = 0, f = 0.0f;
        if (!timed) return;
        if (t >= grid.times[nt - 1]) {
          k0 = nt - 2, f = 1.0f;
        } else if (t > grid.times[0]) {
          while (k0 + 2 < nt && t >= grid.times[k0 + 1]) ++k0;
          const float span = grid.times[k0 + 1] - grid.times[k0];
          f = span > 0.0f ? (t - grid.times[k0]) / span : 0.0f;
        }
      };
      // Corner c at that segment and blend.
      auto at = [&](int k0, float f, int c, float& x, float& y, float& z) {
        const size_t at0 = size_t(k0) * np + size_t(idx[c]);
        x = TX[at0], y = TY[at0], z = TZ[at0];
        if (f > 0.0f) {
          const size_t at1 = at0 + np;
          x += (TX[at1] - x) * f;
          y += (TY[at1] - y) * f;
          z += (TZ[at1] - z) * f;
        }
      };
      auto at_time = [&](float t, int c, float& x, float& y, float& z) {
        int k0;
        float f;
        segment(t, k0, f);
        at(k0, f, c, x, y, z);
      };
      // Static corners seen through the lens: their circle-of-confusion factors, once.
      float dofd[4] = {0, 0, 0, 0};
      if (lens && !timed)
        for (int c = 0; c < 4; ++c) dofd[c] = inv_focus - 1.0f / TZ[idx[c]];
      // One stratum at a time (of time when moving, else of the lens): its samples can only
      // see the micropolygon within the bound of that stratum's times or lens points.
      for (int j = 0; j < spp; ++j) {
        float sb[4] = {bx0, bx1, by0, by1};
        if (timed) {
          const float ta = t_open + t_span * float(j) / float(spp);
          const float tb = t_open + t_span * float(j + 1) / float(spp);
          sb[0] = sb[2] = 1e30f, sb[1] = sb[3] = -1e30f;
          auto add = [&](float t) {
            for (int c = 0; c < 4; ++c) {
              float x, y, z;
              at_time(t, c, x, y, z);
              sb[0] = std::min(sb[0], x), sb[1] = std::max(sb[1], x);
              sb[2] = std::min(sb[2], y), sb[3] = std::max(sb[3], y);
            }
          };
          add(ta), add(tb);
          for (int k = 0; k < nt; ++k)
            if (grid.times[k] > ta && grid.times[k] < tb) add(grid.times[k]);
          if (lens) {
            sb[0] -= std::fabs(kx) * coc, sb[1] += std::fabs(kx) * coc;
            sb[2] -= std::fabs(ky) * coc, sb[3] += std::fabs(ky) * coc;
          }
        } else if (lens && !options_.motion_blur()) {  // (else the strata are of time)
          float lb[4];
          lens_bound(j, lb);
          sb[0] = sb[2] = 1e30f, sb[1] = sb[3] = -1e30f;
          for (int c = 0; c < 4; ++c) {
            const float x = TX[idx[c]], y = TY[idx[c]], z = TZ[idx[c]];
            const float d = inv_focus - 1.0f / z;
            const float xa = x + kx * d * lb[0], xb = x + kx * d * lb[1];
            const float ya = y + ky * d * lb[2], yb = y + ky * d * lb[3];
            sb[0] = std::min({sb[0], xa, xb}), sb[1] = std::max({sb[1], xa, xb});
            sb[2] = std::min({sb[2], ya, yb}), sb[3] = std::max({sb[3], ya, yb});
          }
        }
        if (sb[1] < rx0 || sb[0] >= rx1 || sb[3] < ry0 || sb[2] >= ry1) continue;
        const int px0 = to_pixel(sb[0], spx0, sample_pixels_.x1 - 1);
        const int px1 = to_pixel(sb[1], spx0, sample_pixels_.x1 - 1);
        const int py0 = to_pixel(sb[2], spy0, sample_pixels_.y1 - 1);
        const int py1 = to_pixel(sb[3], spy0, sample_pixels_.y1 - 1);
        for (int py = py0; py <= py1; ++py)
          for (int px = px0; px <= px1; ++px) {
            const size_t base = sample_index(px, py, 0);
            const size_t s = base + size_t(stratum_sample_.empty() ? j : stratum_sample_[base + size_t(j)]);
            const float sxf = sx_[s], syf = sy_[s];
            if (sxf < sb[0] || sxf > sb[1] || syf < sb[2] || syf > sb[3]) continue;
            ++stats_.sample_tests;
            float X[4], Y[4], Z[4];
            int k0 = 0;
            float f = 0.0f;
            segment(timed ? st_[s] : 0.0f, k0, f);
            const float lu = lens ? kx * slu_[s] : 0.0f, lv = lens ? ky * slv_[s] : 0.0f;
            for (int c = 0; c < 4; ++c) {
              at(k0, f, c, X[c], Y[c], Z[c]);
              if (lens) {
                const float d = timed ? inv_focus - 1.0f / Z[c] : dofd[c];
                X[c] += lu * d;
                Y[c] += lv * d;
              }
            }
            output_detail::BilinearQuad q;
            if (!output_detail::setup_quad(X, Y, q)) continue;
            float us[2], vs[2];
            int n = 0;
            if (q.folds) {
              n = output_detail::folded_uv(q, sxf, syf, us, vs);
            } else if (output_detail::outline_covers(q, sxf, syf)) {
              output_detail::quad_uv(q, sxf, syf, us[0], vs[0]);
              n = 1;
            }
            for (int r = 0; r < n; ++r) {
              float w[4];
              output_detail::quad_weights(us[r], vs[r], w);
              const float z = w[0] * Z[0] + w[1] * Z[1] + w[2] * Z[2] + w[3] * Z[3];
              deposit(s, z, w, idx, i00, grid, aov_map);
            }
          }
      }
    }
  }
}

}  // namespace dice
