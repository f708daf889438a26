// CSG tree evaluation (see csg.h): union = any child inside, intersection = every child inside
// (none: outside), difference = the first child inside and none of the others.
#include "dice/output/csg.h"

namespace dice {

int CsgTree::add(CsgOp op, int parent) {
  Node n;
  n.op = op;
  n.parent = parent >= 0 && parent < int(nodes_.size()) ? parent : -1;
  const int id = int(nodes_.size());
  n.root = n.parent >= 0 ? nodes_[size_t(n.parent)].root : id;
  nodes_.push_back(std::move(n));
  if (nodes_[size_t(id)].parent >= 0) nodes_[size_t(nodes_[size_t(id)].parent)].children.push_back(id);
  return id;
}

bool CsgTree::inside(int node, const std::vector<std::uint8_t>& parity) const {
  if (node < 0 || node >= int(nodes_.size())) return false;
  const Node& n = nodes_[size_t(node)];
  switch (n.op) {
    case CsgOp::Primitive: {
      // A primitive solid's own surfaces toggle its parity; solids nested in it (not meaningful
      // in RISpec) count as a union with it.
      if (size_t(node) < parity.size() && parity[size_t(node)]) return true;
      for (int c : n.children)
        if (inside(c, parity)) return true;
      return false;
    }
    case CsgOp::Union:
      for (int c : n.children)
        if (inside(c, parity)) return true;
      return false;
    case CsgOp::Intersection:
      if (n.children.empty()) return false;
      for (int c : n.children)
        if (!inside(c, parity)) return false;
      return true;
    case CsgOp::Difference:
      if (n.children.empty() || !inside(n.children.front(), parity)) return false;
      for (size_t i = 1; i < n.children.size(); ++i)
        if (inside(n.children[i], parity)) return false;
      return true;
  }
  return false;
}

}  // namespace dice
