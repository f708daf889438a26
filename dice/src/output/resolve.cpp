// The stochastic hider's resolving half: per sample, composite the fragments front to back
// (Ci and Oi premultiplied; a matte fragment attenuates what is behind it but adds neither
// colour nor alpha); per pixel, filter the samples under the pixel filter with normalised
// weights (colour, alpha, AOVs), make the depth with the depth filter over the pixel's own
// samples, and pick the object id most of the pixel's samples chose. Then exposure.
#include <algorithm>
#include <cmath>
#include <cstddef>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "dice/output/csg.h"
#include "dice/output/sample_buffer.h"

namespace dice {

void SampleBuffer::composite(size_t s, SampleValue& out, float* aov_out,
                             std::vector<std::int32_t>& order) const {
  out = SampleValue{};
  out.z2 = opaque_z2_[s];
  const bool csg = !csg_list_.empty() && csg_list_[s] >= 0;
  if (list_[s] < 0 && !csg) {
    // Fast path (the common case): at most one opaque fragment. Same arithmetic as below.
    const std::int32_t fi = opaque_[s];
    if (fi < 0) {
      std::fill(aov_out, aov_out + aov_floats_, 0.0f);
      return;
    }
    const Fragment& f = fragments_[size_t(fi)];
    float o[3];
    for (int c = 0; c < 3; ++c) o[c] = std::clamp(f.oi[c], 0.0f, 1.0f);
    out.fragments = 1;
    if (!f.matte) {
      out.r = f.ci[0];
      out.g = f.ci[1];
      out.b = f.ci[2];
      out.a = (o[0] + o[1] + o[2]) * (1.0f / 3.0f);
    }
    if (o[0] >= options_.z_threshold && o[1] >= options_.z_threshold && o[2] >= options_.z_threshold)
      out.z = f.z;
    if ((o[0] + o[1] + o[2]) * (1.0f / 3.0f) >= options_.pick_threshold) {
      out.id = f.id;
      const float* src = fragment_aovs_.data() + size_t(fi) * size_t(aov_floats_);
      std::copy(src, src + aov_floats_, aov_out);
    } else {
      std::fill(aov_out, aov_out + aov_floats_, 0.0f);
    }
    return;
  }
  std::fill(aov_out, aov_out + aov_floats_, 0.0f);
  order.clear();
  const float zo = opaque_z_[s];
  for (std::int32_t f = list_[s]; f >= 0; f = fragments_[size_t(f)].next)
    if (fragments_[size_t(f)].z < zo) order.push_back(f);
  if (csg) csg_survivors(s, zo, order);
  // Insertion order breaks depth ties (lists are built newest first, slots grow with time).
  std::sort(order.begin(), order.end(), [&](std::int32_t x, std::int32_t y) {
    const float zx = fragments_[size_t(x)].z, zy = fragments_[size_t(y)].z;
    return zx < zy || (zx == zy && x < y);
  });
  if (opaque_[s] >= 0) order.push_back(opaque_[s]);
  out.fragments = int(order.size());
  float T[3] = {1.0f, 1.0f, 1.0f};
  float C[3] = {0.0f, 0.0f, 0.0f};
  float A[3] = {0.0f, 0.0f, 0.0f};
  bool have_z = false, have_pick = false;
  for (std::int32_t fi : order) {
    const Fragment& f = fragments_[size_t(fi)];
    float o[3];
    for (int c = 0; c < 3; ++c) o[c] = std::clamp(f.oi[c], 0.0f, 1.0f);
    if (!f.matte)
      for (int c = 0; c < 3; ++c) {
        C[c] += T[c] * f.ci[c];
        A[c] += T[c] * o[c];
      }
    for (int c = 0; c < 3; ++c) T[c] *= 1.0f - o[c];
    if (!have_z && o[0] >= options_.z_threshold && o[1] >= options_.z_threshold &&
        o[2] >= options_.z_threshold) {
      out.z = f.z;
      have_z = true;
    }
    if (!have_pick && (o[0] + o[1] + o[2]) * (1.0f / 3.0f) >= options_.pick_threshold) {
      out.id = f.id;
      const float* src = fragment_aovs_.data() + size_t(fi) * size_t(aov_floats_);
      std::copy(src, src + aov_floats_, aov_out);
      have_pick = true;
    }
    if (T[0] < 1e-6f && T[1] < 1e-6f && T[2] < 1e-6f) break;  // nothing behind shows through
  }
  out.r = C[0];
  out.g = C[1];
  out.b = C[2];
  out.a = (A[0] + A[1] + A[2]) * (1.0f / 3.0f);
}

void SampleBuffer::csg_survivors(size_t s, float zo, std::vector<std::int32_t>& order) const {
  // The sample's hits on solids in front of the nearest opaque surface, front to back; each
  // toggles its primitive's parity and is kept when its top-level solid's inside-ness changes.
  const CsgTree* tree = options_.csg.get();
  const size_t first = order.size();
  for (std::int32_t f = csg_list_[s]; f >= 0; f = fragments_[size_t(f)].next)
    if (fragments_[size_t(f)].z < zo) order.push_back(f);
  auto nearer = [&](std::int32_t x, std::int32_t y) {
    const float zx = fragments_[size_t(x)].z, zy = fragments_[size_t(y)].z;
    return zx < zy || (zx == zy && x < y);
  };
  std::sort(order.begin() + long(first), order.end(), nearer);
  if (!tree || tree->empty()) return;  // no tree: every hit is an ordinary surface
  csg_parity_.assign(tree->size(), 0);
  size_t keep = first;
  for (size_t i = first; i < order.size(); ++i) {
    const int node = fragments_[size_t(order[i])].csg;
    if (node < 0 || size_t(node) >= tree->size()) continue;
    const int root = tree->nodes()[size_t(node)].root;
    const bool before = tree->inside(root, csg_parity_);
    csg_parity_[size_t(node)] ^= 1;
    if (tree->inside(root, csg_parity_) != before) order[keep++] = order[i];
  }
  order.resize(keep);
}

SampleBuffer::SampleValue SampleBuffer::sample_value(int px, int py, int k) const {
  if (!holds(px, py, k)) return {};
  const size_t s = (size_t(py - sample_pixels_.y0) * size_t(sample_pixels_.width()) +
                    size_t(px - sample_pixels_.x0)) * size_t(xs_ * ys_) + size_t(k);
  SampleValue v;
  std::vector<float> aov(static_cast<size_t>(aov_floats_));
  std::vector<std::int32_t> order;
  composite(s, v, aov.data(), order);
  return v;
}

// resolve() loads a sample's r, g, b, a as one vector.
static_assert(offsetof(SampleBuffer::SampleValue, g) == offsetof(SampleBuffer::SampleValue, r) + 4 &&
              offsetof(SampleBuffer::SampleValue, b) == offsetof(SampleBuffer::SampleValue, r) + 8 &&
              offsetof(SampleBuffer::SampleValue, a) == offsetof(SampleBuffer::SampleValue, r) + 12);

void SampleBuffer::resolve(PixelBlock& block) const {
  block.rect = bucket_;
  const size_t npix = size_t(std::max(0, bucket_.width())) * size_t(std::max(0, bucket_.height()));
  for (auto* plane : {&block.r, &block.g, &block.b, &block.a, &block.z}) plane->assign(npix, 0.0f);
  block.id.assign(npix, kNoObject);
  block.aov.resize(aovs_.size());
  for (size_t k = 0; k < aovs_.size(); ++k) {
    block.aov[k].resize(size_t(aovs_[k].components));
    for (auto& plane : block.aov[k]) plane.assign(npix, 0.0f);
  }
  if (npix == 0) return;

  // 1. Composite every sample of the region.
  const int spp = xs_ * ys_;
  const size_t nsamples = sx_.size();
  // (Scratch kept from bucket to bucket: no allocation per bucket.)
  std::vector<SampleValue>& value = resolve_values_;
  std::vector<float>& aov = resolve_aovs_;
  std::vector<std::int32_t>& order = resolve_order_;
  value.resize(nsamples);
  aov.resize(nsamples * size_t(aov_floats_));
  for (size_t s = 0; s < nsamples; ++s)
    composite(s, value[s], aov.data() + s * size_t(aov_floats_), order);

  // 2. Filter to pixels.
  const PixelFilter& filter = options_.filter;
  const int mx = margin(filter.xwidth), my = margin(filter.ywidth);
  const int sw = sample_pixels_.width();
  // Separable filters: each sample's 1-D weights towards the 2m+1 pixel columns and rows it can
  // reach, computed once instead of once per (pixel, sample) pair.
  const bool separable = filter_is_separable(filter.type);
  const int nwx = 2 * mx + 1, nwy = 2 * my + 1;
  std::vector<float>& wx = resolve_wx_;
  std::vector<float>& wy = resolve_wy_;
  if (separable) {
    // (Offset-major, [i * nsamples + s], so one offset's weights of a pixel's samples are
    // consecutive.)
    wx.resize(nsamples * size_t(nwx));
    wy.resize(nsamples * size_t(nwy));
    size_t s = 0;
    for (int py = sample_pixels_.y0; py < sample_pixels_.y1; ++py)
      for (int px = sample_pixels_.x0; px < sample_pixels_.x1; ++px)
        for (int k = 0; k < spp; ++k, ++s) {
          for (int i = 0; i < nwx; ++i)  // target column x = px + i - mx
            wx[size_t(i) * nsamples + s] =
                filter_eval_1d(filter.type, sx_[s] - (float(px + i - mx) + 0.5f), filter.xwidth);
          for (int j = 0; j < nwy; ++j)
            wy[size_t(j) * nsamples + s] =
                filter_eval_1d(filter.type, sy_[s] - (float(py + j - my) + 0.5f), filter.ywidth);
        }
  }
  std::vector<double> acc(size_t(4 + aov_floats_));
  std::vector<std::uint32_t> ids;
  std::vector<int> counts;
  std::vector<float> nearest;
  for (int y = bucket_.y0; y < bucket_.y1; ++y) {
    for (int x = bucket_.x0; x < bucket_.x1; ++x) {
      const float cx = float(x) + 0.5f, cy = float(y) + 0.5f;
      // Branch-free over the reachable samples (about half have weight 0): a sample of weight 0
      // adds an exact 0 (never 0 times its value, which may be infinite), so the sums are the
      // same numbers as skipping it; r, g and b, a are summed two at a time (SSE2 doubles: the
      // same IEEE operations in the same order per channel).
      double wsum = 0.0;
      if (aov_floats_ > 0) std::fill(acc.begin(), acc.end(), 0.0);
#if defined(__SSE2__)
      __m128d sum_rg = _mm_setzero_pd(), sum_ba = _mm_setzero_pd();
#else
      double sr = 0.0, sg = 0.0, sb = 0.0, sa = 0.0;
#endif
      for (int py = y - my; py <= y + my; ++py)
        for (int px = x - mx; px <= x + mx; ++px) {
          const size_t base =
              (size_t(py - sample_pixels_.y0) * size_t(sw) + size_t(px - sample_pixels_.x0)) *
              size_t(spp);
          const float* wxs = separable ? wx.data() + size_t(x - px + mx) * nsamples + base : nullptr;
          const float* wys = separable ? wy.data() + size_t(y - py + my) * nsamples + base : nullptr;
          const SampleValue* vs = value.data() + base;
          for (int k = 0; k < spp; ++k) {
            const float w = separable ? wxs[k] * wys[k]
                                      : filter_eval(filter, sx_[base + size_t(k)] - cx,
                                                    sy_[base + size_t(k)] - cy);
            const double dw = double(w);
            const SampleValue& v = vs[k];
            wsum += dw;
#if defined(__SSE2__)
            const __m128d vw = _mm_set1_pd(dw);
            const __m128d use = _mm_cmpneq_pd(vw, _mm_setzero_pd());
            const __m128 rgba = _mm_loadu_ps(&v.r);
            const __m128d rg = _mm_cvtps_pd(rgba), ba = _mm_cvtps_pd(_mm_movehl_ps(rgba, rgba));
            sum_rg = _mm_add_pd(sum_rg, _mm_and_pd(use, _mm_mul_pd(vw, rg)));
            sum_ba = _mm_add_pd(sum_ba, _mm_and_pd(use, _mm_mul_pd(vw, ba)));
#else
            const bool use = w != 0.0f;
            sr += use ? dw * v.r : 0.0;
            sg += use ? dw * v.g : 0.0;
            sb += use ? dw * v.b : 0.0;
            sa += use ? dw * v.a : 0.0;
#endif
          }
          if (aov_floats_ > 0)
            for (int k = 0; k < spp; ++k) {
              const size_t s = base + size_t(k);
              const float w = separable ? wxs[k] * wys[k] : filter_eval(filter, sx_[s] - cx, sy_[s] - cy);
              if (w == 0.0f) continue;
              const float* av = aov.data() + s * size_t(aov_floats_);
              for (int c = 0; c < aov_floats_; ++c) acc[size_t(4 + c)] += double(w) * av[c];
            }
        }
#if defined(__SSE2__)
      _mm_storeu_pd(&acc[0], sum_rg);
      _mm_storeu_pd(&acc[2], sum_ba);
#else
      acc[0] = sr, acc[1] = sg, acc[2] = sb, acc[3] = sa;
#endif
      const size_t own =
          (size_t(y - sample_pixels_.y0) * size_t(sw) + size_t(x - sample_pixels_.x0)) *
          size_t(spp);
      if (std::fabs(wsum) < 1e-12) {
        // A filter narrower than the sample spacing: fall back to the pixel's own samples.
        std::fill(acc.begin(), acc.end(), 0.0);
        for (int k = 0; k < spp; ++k) {
          const SampleValue& v = value[own + size_t(k)];
          acc[0] += v.r;
          acc[1] += v.g;
          acc[2] += v.b;
          acc[3] += v.a;
          const float* av = aov.data() + (own + size_t(k)) * size_t(aov_floats_);
          for (int c = 0; c < aov_floats_; ++c) acc[size_t(4 + c)] += av[c];
        }
        wsum = spp;
      }
      const size_t i = block.index(x, y);
      const double inv = 1.0 / wsum;
      block.r[i] = float(acc[0] * inv);
      block.g[i] = float(acc[1] * inv);
      block.b[i] = float(acc[2] * inv);
      block.a[i] = float(acc[3] * inv);
      int c = 0;
      for (size_t k = 0; k < aovs_.size(); ++k)
        for (auto& plane : block.aov[k]) plane[i] = float(acc[size_t(4 + c++)] * inv);

      // Depth: the pixel's own samples.
      float zr;
      switch (options_.depth_filter) {
        case DepthFilter::max: {
          zr = -std::numeric_limits<float>::infinity();
          for (int k = 0; k < spp; ++k) zr = std::max(zr, value[own + size_t(k)].z);
          break;
        }
        case DepthFilter::average: {
          double sum = 0;
          int n = 0;
          for (int k = 0; k < spp; ++k)
            if (std::isfinite(value[own + size_t(k)].z)) {
              sum += value[own + size_t(k)].z;
              ++n;
            }
          zr = n ? float(sum / n) : std::numeric_limits<float>::infinity();
          break;
        }
        case DepthFilter::midpoint: {
          zr = std::numeric_limits<float>::infinity();
          for (int k = 0; k < spp; ++k) {
            const SampleValue& v = value[own + size_t(k)];
            const float m = std::isfinite(v.z2) && std::isfinite(v.z) ? 0.5f * (v.z + v.z2) : v.z;
            zr = std::min(zr, m);
          }
          break;
        }
        case DepthFilter::min:
        default: {
          zr = std::numeric_limits<float>::infinity();
          for (int k = 0; k < spp; ++k) zr = std::min(zr, value[own + size_t(k)].z);
          break;
        }
      }
      block.z[i] = zr;

      // Object id: the one most of the pixel's samples picked; ties go to the nearer.
      ids.clear();
      counts.clear();
      nearest.clear();
      for (int k = 0; k < spp; ++k) {
        const SampleValue& v = value[own + size_t(k)];
        size_t j = 0;
        while (j < ids.size() && ids[j] != v.id) ++j;
        if (j == ids.size()) {
          ids.push_back(v.id);
          counts.push_back(0);
          nearest.push_back(std::numeric_limits<float>::infinity());
        }
        ++counts[j];
        nearest[j] = std::min(nearest[j], v.z);
      }
      size_t best = 0;
      for (size_t j = 1; j < ids.size(); ++j)
        if (counts[j] > counts[best] || (counts[j] == counts[best] && nearest[j] < nearest[best]))
          best = j;
      block.id[i] = ids[best];
    }
  }
}

void apply_exposure(PixelBlock& block, float gain, float gamma) {
  if (gain == 1.0f && gamma == 1.0f) return;
  const bool power = gamma != 1.0f && gamma > 0.0f && std::isfinite(gamma);
  const float inv_gamma = power ? 1.0f / gamma : 1.0f;
  for (auto* plane : {&block.r, &block.g, &block.b})
    for (float& v : *plane) {
      v *= gain;
      if (power) v = std::pow(std::max(v, 0.0f), inv_gamma);
    }
}

}  // namespace dice
