// Internal: SampleBuffer::deposit, the part of sampling after a sample is known to be covered:
// depth clipping, ClippingPlane, the opaque early-out, and the fragment it becomes (shared by
// the static sampler in sample_buffer.cpp and the motion/lens sampler in sample_blur.cpp).
#pragma once

#include <algorithm>

#include "dice/output/sample_buffer.h"

namespace dice {

namespace output_detail {
constexpr size_t kMaxFragments = size_t(1) << 24;  // per bucket; beyond, transparent hits drop
}

[[gnu::always_inline]] inline void SampleBuffer::deposit(size_t s, float z, const float* w,
                                                         const int* vi, int flat_vertex,
                                                         const MicroGrid& grid,
                                                         const int* aov_map) {
  using output_detail::kMaxFragments;
  // The micropolygon's bilinear weights on its four corners.
  auto lerp4 = [&](const float* d) {
    return w[0] * d[vi[0]] + w[1] * d[vi[1]] + w[2] * d[vi[2]] + w[3] * d[vi[3]];
  };
  if (!(z >= options_.near_clip && z <= options_.far_clip)) return;
  if (grid.lod_lo > 0.0f || grid.lod_hi < 1.0f) {
    const float l = lod_of_sample(s);
    if (!(l >= grid.lod_lo && l < grid.lod_hi)) return;
  }
  if (!options_.clip_planes.empty()) {
    for (const RasterClipPlane& cp : options_.clip_planes)
      if (cp.clips(sx_[s], sy_[s], z)) return;
  }
  const bool csg = grid.csg_node >= 0;
  if (z >= opaque_z_[s]) {
    // Hidden behind the nearest opaque surface; still the second-nearest candidate.
    if (!csg && z < opaque_z2_[s]) {
      bool opaque = true;
      for (int ch = 0; ch < 3; ++ch) {
        const float* o = grid.oi[ch];
        const float ov =
            !o ? 1.0f : (grid.flat ? o[flat_vertex] : lerp4(o));
        opaque = opaque && ov >= options_.opaque_threshold;
      }
      if (opaque) opaque_z2_[s] = z;
    }
    return;
  }
  float ci[3], oi[3];
  for (int ch = 0; ch < 3; ++ch) {
    const float* cp = grid.ci[ch];
    const float* op = grid.oi[ch];
    if (grid.flat) {
      ci[ch] = cp ? cp[flat_vertex] : 0.0f;
      oi[ch] = op ? op[flat_vertex] : 1.0f;
    } else {
      ci[ch] = cp ? lerp4(cp) : 0.0f;
      oi[ch] = op ? lerp4(op) : 1.0f;
    }
  }
  // A solid's hit never hides anything by itself: whether it is visible is decided in composite.
  const bool opaque = !csg && oi[0] >= options_.opaque_threshold &&
                      oi[1] >= options_.opaque_threshold && oi[2] >= options_.opaque_threshold;
  std::int32_t slot;
  if (opaque) {
    opaque_z2_[s] = opaque_z_[s];
    opaque_z_[s] = z;
    slot = opaque_[s];
    if (slot < 0) {
      if (fragments_.size() >= kMaxFragments) return;
      slot = std::int32_t(fragments_.size());
      fragments_.push_back({});
      fragment_aovs_.resize(fragments_.size() * size_t(aov_floats_));
      opaque_[s] = slot;
    }
  } else {
    if (fragments_.size() >= kMaxFragments) return;
    slot = std::int32_t(fragments_.size());
    fragments_.push_back({});
    fragment_aovs_.resize(fragments_.size() * size_t(aov_floats_));
  }
  ++stats_.fragments;
  Fragment& f = fragments_[size_t(slot)];
  f.z = z;
  for (int ch = 0; ch < 3; ++ch) {
    f.ci[ch] = ci[ch];
    f.oi[ch] = oi[ch];
  }
  f.id = grid.object_id;
  f.matte = grid.matte;
  f.csg = std::int16_t(csg ? grid.csg_node : -1);
  if (csg) {
    if (csg_list_.empty()) csg_list_.assign(sx_.size(), -1);
    f.next = csg_list_[s];
    csg_list_[s] = slot;
  } else if (!opaque) {
    f.next = list_[s];
    list_[s] = slot;
  } else {
    f.next = -1;
  }
  float* out = fragment_aovs_.data() + size_t(slot) * size_t(aov_floats_);
  for (size_t k2 = 0; k2 < aovs_.size(); ++k2) {
    const int g = aov_map[k2];
    const int nc = aovs_[k2].components;
    for (int ch = 0; ch < nc; ++ch) {
      float val = 0.0f;
      if (g >= 0) {
        const MicroGridAov& ga = grid.aovs[size_t(g)];
        const int gc = std::min(ch, std::max(ga.components, 1) - 1);
        const float* d = (gc < 3) ? ga.data[gc] : nullptr;
        if (d) val = grid.flat ? d[flat_vertex] : lerp4(d);
      }
      *out++ = val;
    }
  }
}

}  // namespace dice
