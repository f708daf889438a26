// Primitive: anything that can bound, split and dice. The renderer only ever sees this
// interface; quadrics, polygons and patches implement it today, and NuPatch, SubdivisionMesh,
// Points, Curves, Blobby and Procedural fit the same shape (a Procedural's split() runs its
// program; a SubdivisionMesh splits into patches; Points and Curves dice into grids of their own).
//
//   renderer: bound() (+ displacement bound) --> cull / eye-split --> estimate() --> split() or dice()
//
// Every piece carries a deterministic key (root sequence number + split path) so that the
// renderer can process pieces and grids in the same order whatever the thread count, and so that
// one object's pieces can be re-diced identically for the debugger.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "dice/camera.h"
#include "dice/grid.h"

namespace dice {

// A dicing decision: points per row / column, or "too big, split" (split_u tells which way).
struct DiceEstimate {
  int nu = 0, nv = 0;
  bool diceable = false;
  bool split_u = true;
};

class Primitive;

// The renderer's decision for any piece (cull, split, or dice at `e`), the same one it takes
// when it meets that piece. A surface piece asks it about the pieces of its own root across
// its edges, so that grids split to different depths stitch their T-junctions (docs/dice.md).
class SplitOracle {
 public:
  enum class Decision { Cull, Split, Dice };
  virtual Decision decide(const Primitive& p, DiceEstimate& e) const = 0;

 protected:
  ~SplitOracle() = default;
};

// The renderer-wide dicing parameters a primitive needs to choose its grid size.
struct DiceSettings {
  const Camera* camera = nullptr;
  float shading_rate = 1.0f;  // micropolygon area in pixels (from the primitive's attributes)
  int max_grid_size = 256;    // points per grid (Option "limits" "gridsize")
  const SplitOracle* oracle = nullptr;  // null: no stitching across split depths
};

// Deterministic identity of a piece: the primitive's sequence number in the scene and its
// split path (one bit per binary split, from the root; depth counts the bits). The path is
// 128 bits wide so that a group's halving (20 levels for a million items), nested procedurals
// and the surface splits together have room for kMaxDepth levels.
using PiecePath = unsigned __int128;
struct PieceKey {
  static constexpr int kMaxDepth = 127;  // bits below the leading 1
  uint64_t root = 0;
  PiecePath path = 1;  // leading 1 marks the depth
  bool operator<(const PieceKey& o) const { return root != o.root ? root < o.root : path < o.path; }
  bool operator==(const PieceKey& o) const { return root == o.root && path == o.path; }
  PieceKey child(unsigned bit) const { return {root, (path << 1) | PiecePath(bit & 1u)}; }
  int depth() const {
    const uint64_t hi = uint64_t(path >> 64), lo = uint64_t(path);
    return hi ? 127 - __builtin_clzll(hi) : 63 - __builtin_clzll(lo);
  }
  // The low and high 64 bits (hashing; the high part is 0 below depth 64).
  uint64_t path_lo() const { return uint64_t(path); }
  uint64_t path_hi() const { return uint64_t(path >> 64); }
};

class Primitive {
 public:
  virtual ~Primitive();
  // Camera-space bound of the undisplaced geometry.
  virtual Box3 bound() const = 0;
  // Grid size for these settings, or that it must split.
  virtual DiceEstimate estimate(const DiceSettings& s) const = 0;
  // Replaces this piece by smaller ones (appended to `out`). `hint` is the estimate's choice.
  // A primitive that cannot split further appends nothing (the renderer then drops it).
  virtual void split(const DiceEstimate& hint, std::vector<std::unique_ptr<Primitive>>& out) const = 0;
  // Dices into `grid` (allocated here: nu × nv points): camera-space P, N, Ng, derivatives,
  // u, v, s, t, Cs, Os and primitive variables. Returns false on a degenerate piece.
  virtual bool dice(const DiceSettings& s, const DiceEstimate& e, Grid& grid) const = 0;

  // Which scene object this piece belongs to (index into Scene::objects).
  uint32_t object = 0;
  PieceKey key;
  // Eye splits among the splits that made this piece (set by the renderer; Option "limits"
  // "eyesplits" bounds them).
  uint8_t eye_splits = 0;
};

using PrimitivePtr = std::unique_ptr<Primitive>;

}  // namespace dice
