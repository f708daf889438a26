// ItemGroup: lazy halves of a large request (see item_group.h).
#include "item_group.h"

namespace dice::detail {

PieceKey child_key(const PieceKey& k, int i, int n) {
  int bits = 0;
  while ((int64_t(1) << bits) < int64_t(n)) ++bits;  // n < 2^31: at most 31 bits
  PieceKey c = k;
  c.path = (k.path << bits) | PiecePath(i);
  return c;
}

ItemGroup::ItemGroup(std::shared_ptr<const ItemSource> src, size_t i0, size_t i1)
    : src_(std::move(src)), i0_(i0), i1_(i1) {
  for (size_t i = i0; i < i1; ++i) obj_bound_.extendBy(src_->item_bound(i));
}

Box3 ItemGroup::bound() const {
  Box3 out;
  if (obj_bound_.isEmpty()) return out;
  auto add = [&](const M44& m) {
    for (int i = 0; i < 8; ++i) {
      V3 c((i & 1) ? obj_bound_.max.x : obj_bound_.min.x,
           (i & 2) ? obj_bound_.max.y : obj_bound_.min.y,
           (i & 4) ? obj_bound_.max.z : obj_bound_.min.z);
      V3 r;
      m.multVecMatrix(c, r);
      out.extendBy(r);
    }
  };
  add(src_->to_camera);
  for (const M44& m : src_->motion_to_camera) add(m);  // the whole path of a moving transform
  return out;
}

DiceEstimate ItemGroup::estimate(const DiceSettings&) const {
  DiceEstimate e;
  e.diceable = false;
  return e;
}

void ItemGroup::split(const DiceEstimate&, std::vector<PrimitivePtr>& out) const {
  if (i1_ - i0_ > 1) {
    size_t m = i0_ + (i1_ - i0_) / 2;
    for (unsigned h = 0; h < 2; ++h) {
      auto g = std::make_unique<ItemGroup>(src_, h ? m : i0_, h ? i1_ : m);
      if (g->obj_bound_.isEmpty()) continue;
      g->object = object;
      g->key = key.child(h);
      out.push_back(std::move(g));
    }
    return;
  }
  if (i1_ > i0_) src_->make_pieces(i0_, key, object, out);
}

}  // namespace dice::detail
