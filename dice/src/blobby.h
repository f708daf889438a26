// Internal: Blobby implicit surfaces (RISpec 3.2.1 §5.6).
//
//   Blobby nleaf [code] [floats] [strings] --BlobbyField::compile--> a program of primitive fields
//     (constant, ellipsoid, segment, repelling plane) and combiners (add, multiply, max, min,
//     subtract, divide, negate, identity); value, gradient, per-leaf weights, interval bounds.
//   build_blobby --> one BlobbyRegion over a lattice covering the field's support:
//     split: halves of the lattice box, those whose field interval cannot reach the threshold
//     dropped; a region of at most 8³ cells is polygonised (marching tetrahedra, vertices found
//     on the exact field) into triangles, each cut into three quads (like polygons) that are
//     projected onto the implicit surface when diced: every grid point lies on the surface and
//     its normal is the field's gradient. Primitive variables (nleaf items) are blended by the
//     leaves' field values.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "surface.h"

namespace dice::detail {

// The level set drawn (Aqsis's value: an isolated unit ellipsoid has radius 1/2).
constexpr float kBlobbyThreshold = 0.421875f;

struct Interval {
  float lo = 0, hi = 0;
};

// A depth map (z-file) for repelling planes: depths seen from its camera and its matrices.
struct BlobbyDepthMap {
  int width = 0, height = 0;
  std::vector<float> z;
  M44 world_to_camera, world_to_screen;
  // Height of a world-space point above the stored surface along the map's view direction
  // (positive: in front of the stored depth); false outside the map or behind its camera.
  bool height_above(const V3& world, float& h) const;
};

// Reads a z-file or shadow map written by buffy (Display "zfile"/"shadow", MakeShadow).
std::shared_ptr<const BlobbyDepthMap> load_blobby_depth_map(const std::string& path,
                                                            std::string* why);

class BlobbyField {
 public:
  struct Input {
    int nleaf = 0;
    std::vector<int> code;
    std::vector<float> floats;
    std::vector<std::string> strings;
  };
  // Resolves a repeller's depth map name (nullptr: not found; `why` says so).
  using MapLoader =
      std::function<std::shared_ptr<const BlobbyDepthMap>(const std::string&, std::string* why)>;
  // Decodes the program. Errors (bad opcode, operand out of range, a reference to a later
  // instruction, too few floats) fail with `error`; `warning` collects non-fatal notes (a
  // repeller whose map cannot be read contributes nothing).
  static std::shared_ptr<BlobbyField> compile(const Input& in, const M44& object_to_world,
                                              const MapLoader& maps, std::string* error,
                                              std::string* warning);

  int leaves() const { return int(leaves_.size()); }
  // Object-space box outside which every bounded leaf is zero (empty: no bounded leaf).
  const Box3& bound() const { return bound_; }
  // Smallest radius of a bounded leaf's support (object space), for the lattice size.
  float smallest_leaf() const { return smallest_; }
  // Field value; with grad, its gradient; with weights (leaves() floats), each leaf's value.
  // `active` (optional, leaves() flags) marks leaves that can be non-zero here; the others
  // are taken as 0 (a region's leaves whose support misses it).
  float eval(const V3& p, V3* grad = nullptr, float* weights = nullptr,
             const std::vector<char>* active = nullptr) const;
  // A conservative range of the field over an object-space box.
  Interval range(const Box3& b) const;
  // Leaves whose support meets the box (all unbounded leaves too).
  std::vector<char> active_in(const Box3& b) const;

  // Deformation motion (a MotionBegin block of Blobby requests with the same code and other
  // floats). Whether `o` has the same program (opcodes, operands, leaf kinds).
  bool same_program(const BlobbyField& o) const;
  // Where the point p (object space) moves with leaf i when the field becomes `later`: an
  // ellipsoid's or segment's blob-space coordinates are kept (a segment's relative to its
  // closest axis point, scaled by the change of radius); other leaves do not move it.
  V3 carry(int i, const BlobbyField& later, const V3& p) const;
  // A box holding carry(i, later, p) for every p in b.
  Box3 carry_box(int i, const BlobbyField& later, const Box3& b) const;

 private:
  enum class Op : uint8_t { Constant, Ellipsoid, Segment, Repeller, Add, Mul, Max, Min, Sub, Div,
                            Neg, Identity };
  struct Instr {
    Op op = Op::Constant;
    int leaf = -1;                 // primitive fields: the leaf number
    std::vector<int> args;         // combiners: earlier instruction numbers
  };
  struct Leaf {
    Op op = Op::Constant;
    float c = 0;                   // constant
    M44 inv;                       // ellipsoid, segment: object → blob space
    V3 p0, p1;                     // segment end points (blob space)
    float radius = 1;              // segment
    float A = 0, B = 0, C = 0, D = 0;  // repeller
    std::shared_ptr<const BlobbyDepthMap> map;
    M44 to_world;                  // repeller: object → world
    M44 fwd;                       // ellipsoid, segment: blob → object space (inv's inverse)
    Box3 support;                  // object space (empty: unbounded)
    float sigma = 1;               // largest stretch of `inv` (object → blob lengths)
  };
  float leaf_value(const Leaf& l, const V3& p, V3* grad) const;
  Interval leaf_range(const Leaf& l, const Box3& b) const;

  std::vector<Instr> prog_;
  std::vector<Leaf> leaves_;
  Box3 bound_;
  float smallest_ = 1;
};

// The lattice cell (object space) for a blobby seen by this camera: about kBlobbyCellPixels
// raster pixels (times the square root of the shading rate) at the bound's nearest depth.
constexpr float kBlobbyCellPixels = 12.0f;
float blobby_cell_size(const Camera& cam, const BlobbyField& field, const PrimitiveInfo& info);

// Appends the Blobby's root region (key.root = seq). `cell` is the lattice cell size wanted in
// object space (from the shading rate and the camera); the lattice is capped at 128 cells a side.
// `later`: deformation motion, the field at each later time of info->motion_times (same
// program as `field`, checked by the caller). The surface is polygonised at the first time;
// each diced point moves to a later time by its leaves' motions (carry) blended by their
// normalised field values at the point, so a lone blob moves and grows exactly.
bool build_blobby(std::shared_ptr<const BlobbyField> field,
                  const std::shared_ptr<const PrimitiveInfo>& info, int nleaf, float cell,
                  uint32_t object, uint64_t& seq, std::vector<PrimitivePtr>& out,
                  std::string* error,
                  std::vector<std::shared_ptr<const BlobbyField>> later = {});

}  // namespace dice::detail
