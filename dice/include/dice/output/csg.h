// CsgTree: the solids of a frame (SolidBegin/SolidEnd), as the hider resolves them per sample.
//
//   SolidBegin "union" | "intersection" | "difference" | "primitive"  -> one node each, nested
//   a grid of a surface inside a "primitive" solid carries that node (MicroGrid::csg_node)
//
// Per sample, the hider keeps every hit on a solid's surfaces (no early-out), sorts them by
// depth and walks them front to back: each hit toggles its primitive's inside parity (the eye is
// outside every solid); a hit is a visible boundary of the composite solid, and kept, exactly
// when the inside-ness of its top-level solid changes. Everything else is discarded, so a
// difference shows the subtracted solid's inner surface where it bites (as PRMan and Aqsis do).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace dice {

enum class CsgOp : std::uint8_t { Primitive, Union, Intersection, Difference };

class CsgTree {
 public:
  struct Node {
    CsgOp op = CsgOp::Primitive;
    int parent = -1;
    int root = 0;  // the top-level solid containing this node
    std::vector<int> children;
  };
  // Adds a node under `parent` (-1: a top-level solid); returns its index.
  int add(CsgOp op, int parent);
  const std::vector<Node>& nodes() const { return nodes_; }
  size_t size() const { return nodes_.size(); }
  bool empty() const { return nodes_.empty(); }
  // Whether the point is inside `node`, given each primitive node's inside parity (index =
  // node, nonzero = inside; entries of non-primitive nodes are ignored).
  bool inside(int node, const std::vector<std::uint8_t>& parity) const;

 private:
  std::vector<Node> nodes_;
};

}  // namespace dice
