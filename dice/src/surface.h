// Internal: parametric surfaces and the piece type every surface primitive splits into.
//
//   RIB primitive --builder--> PrimitiveInfo (transform, attributes, primvars, shared)
//                              + one SurfaceRoot per patch (a Surface + how it reads primvars)
//   SurfacePiece = (root, [u0,u1]×[v0,v1] of the root's local parameters)
//   split halves the range; dice evaluates the root over whole rows of the range.
//
// Pieces of one root evaluate the same function at the same (dyadic) parameters, so edges shared
// by split siblings are bitwise identical; see docs/dice.md for the crack rules.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "dice/primitive.h"
#include "dice/scene.h"
#include "ribparse/param_list.h"

namespace dice::detail {

// A primitive variable as given in RIB.
struct PrimvarSource {
  std::string name;
  VarType type = VarType::Float;
  ribparse::StorageClass cls = ribparse::StorageClass::Uniform;
  int components = 1;  // floats per item (element components × array size)
  int array_size = 1;
  std::vector<float> values;
  std::vector<std::string> strings;
};

// What all pieces of one RIB primitive share.
struct PrimitiveInfo {
  M44 to_camera;         // object → camera for points and vectors
  M44 normal_to_camera;  // inverse transpose, for normals
  bool flip_normals = false;  // orientation does not match the handedness of to_camera
  std::shared_ptr<const Attributes> attrs;
  std::vector<PrimvarSource> vars;
  int iN = -1, iCs = -1, iOs = -1, is = -1, it = -1, ist = -1;  // standard variables present
  bool polygon = false;  // s,t default to object (x, y) rather than (u, v)
  // Motion blur: the times of a MotionBegin block (empty: static) and, for a moving transform,
  // object → camera at each time (empty: to_camera at every time).
  std::vector<float> motion_times;
  std::vector<M44> motion_to_camera;
};

// One corner value as a weighted sum of up to four source items.
struct Corner {
  int idx[4] = {0, 0, 0, 0};
  float w[4] = {1, 0, 0, 0};
  int n = 1;
};

// How one root reads the primitive's variables.
struct PrimvarBinding {
  int uniform_index = 0;
  std::array<Corner, 4> varying;      // corners (0,0) (1,0) (0,1) (1,1)
  std::array<Corner, 4> facevarying;  // same, indexing face-vertex data
  std::array<Corner, 4> vertex4;      // vertex class on bilinear surfaces and quadrics
  std::array<int, 16> vertex16{};     // vertex class on bicubic surfaces (control point items)
  bool bicubic = false;
};

// A surface in object space over local (u, v) ∈ [0,1]².
class Surface {
 public:
  virtual ~Surface() = default;
  // Evaluates the n points (us[i], v) of one row into P, dPdu, dPdv at grid offset `off`.
  virtual void eval_row(const float* us, int n, float v, Grid& g, size_t off) const = 0;
  // A conservative object-space bound of the sub-rectangle.
  virtual Box3 bound(float u0, float u1, float v0, float v1) const = 0;
  // Bicubic surfaces: the 4 basis weights in u (or v) at t, used for vertex variables.
  virtual void weights(float t, bool in_u, float w[4]) const {}
  // Surfaces with their own interpolation for vertex (and varying, facevarying) variables
  // (NURBS, subdivision limit surfaces): writes component c of `src` at the points
  // (us[i], vs[j]) into dst[j * nu + i] and returns true; the default (false) uses the
  // binding's corners instead.
  virtual bool fill_var(const PrimvarSource& src, int c, const float* us, int nu,
                           const float* vs, int nv, float* dst) const {
    return false;
  }
};

struct SurfaceRoot {
  std::shared_ptr<const Surface> surface;
  std::shared_ptr<const PrimitiveInfo> info;
  // Deformation motion: the surface at each later time of info->motion_times (the same
  // parameterisation: a MotionBegin block of one request with the same topology); empty when
  // only the transform moves.
  std::vector<std::shared_ptr<const Surface>> motion_surfaces;
  int motion_samples() const { return int(info->motion_times.size()); }
  const Surface& surface_at(int k) const {
    return k == 0 || motion_surfaces.empty() ? *surface : *motion_surfaces[size_t(k - 1)];
  }
  const M44& to_camera_at(int k) const {
    return info->motion_to_camera.empty() ? info->to_camera : info->motion_to_camera[size_t(k)];
  }
  PrimvarBinding binding;
  // The root's (u, v) in the primitive's parameterisation: global = g0 + local * (g1 - g0).
  float gu0 = 0, gu1 = 1, gv0 = 0, gv1 = 1;
  // The global (u, v) rectangle the texture coordinates' corners are assigned to (NuPatch:
  // [umin, umax] × [vmin, vmax]); s, t default to the bilinear map of this rectangle.
  float su0 = 0, su1 = 1, sv0 = 0, sv1 = 1;
};

class SurfacePiece : public Primitive {
 public:
  SurfacePiece(std::shared_ptr<const SurfaceRoot> root, float u0, float u1, float v0, float v1)
      : root_(std::move(root)), u0_(u0), u1_(u1), v0_(v0), v1_(v1) {}
  Box3 bound() const override;
  DiceEstimate estimate(const DiceSettings& s) const override;
  void split(const DiceEstimate& hint, std::vector<PrimitivePtr>& out) const override;
  bool dice(const DiceSettings& s, const DiceEstimate& e, Grid& grid) const override;

  const SurfaceRoot& root() const { return *root_; }
  float u0() const { return u0_; }
  float u1() const { return u1_; }
  float v0() const { return v0_; }
  float v1() const { return v1_; }

 private:
  // Raster polyline length of an edge: along u at v (in_u) or along v at u.
  float edge_length(const DiceSettings& s, bool in_u, float fixed, float a, float b) const;
  // Segments boundary side k (0 top v=v0, 1 right u=u1, 2 bottom v=v1, 3 left u=u0) asks for
  // by its own geometry, at most the estimate's grid (the same number from either side).
  int natural_rate(const DiceSettings& s, const DiceEstimate& e, int k) const;
  // Stitching across split depths (stitch.cpp): asks s.oracle for the pieces of this root
  // across each side, raises the grid (nu, nv points) where a finer neighbour needs it and
  // fills each side's spans. False (nothing changed) when there is no oracle or nothing to do.
  bool plan_stitch(const DiceSettings& s, const DiceEstimate& e, int& nu, int& nv,
                   std::vector<Grid::EdgeSpan> spans[4]) const;
  void interpolate_vars(Grid& g, const std::vector<float>& us,
                        const std::vector<float>& vs) const;
  std::shared_ptr<const SurfaceRoot> root_;
  float u0_, u1_, v0_, v1_;
};

// ---- builders (one per RIB primitive family); each appends pieces for `info` ----
enum class QuadricKind { Sphere, Cone, Cylinder, Hyperboloid, Paraboloid, Disk, Torus };
struct QuadricParams {
  QuadricKind kind = QuadricKind::Sphere;
  float a = 1, b = 0, c = 0, d = 0, e = 0;  // per kind, see quadrics.cpp
  V3 p1, p2;                                // hyperboloid
  float thetamax = 360;
};
std::unique_ptr<Surface> make_quadric(const QuadricParams& q);

// Bilinear surface through 4 corner points (0,0) (1,0) (0,1) (1,1).
std::unique_ptr<Surface> make_bilinear(const std::array<V3, 4>& p);
// Bicubic surface: 16 control points (u fastest) with basis matrices (RenderMan convention:
// P(u,v) = [u³ u² u 1]·Mu·G·Mvᵀ·[v³ v² v 1]ᵀ, each M given row-major as in RIB).
std::unique_ptr<Surface> make_bicubic(const std::array<V3, 16>& p, const std::array<float, 16>& mu,
                                      const std::array<float, 16>& mv);

// Builds PrimitiveInfo from a parameter list (all variables except P/Pw/Pz are kept).
std::shared_ptr<PrimitiveInfo> make_info(const ribparse::ParamList& params, const M44& to_camera,
                                         std::shared_ptr<const Attributes> attrs);

// Reads positions from P (3 floats), Pw (4, divided by w) or Pz (height field over (u, v) grid
// of size nu × nv); empty when none.
std::vector<V3> read_positions(const ribparse::ParamList& params, int nu = 0, int nv = 0);

}  // namespace dice::detail

namespace dice::detail {
// Root builders: append one SurfacePiece per patch (key.root = `seq`, object = `object`).
// PatchMesh (Patch is the 1×1 case): `P` has nu·nv points, u fastest.
bool build_patch_mesh(bool bicubic, int nu, bool uperiodic, int nv, bool vperiodic,
                      const std::vector<V3>& P, const std::shared_ptr<const PrimitiveInfo>& info,
                      uint32_t object, uint64_t& seq, std::vector<PrimitivePtr>& out,
                      std::string* error);
// PointsGeneralPolygons (and the three simpler polygon requests): polygons with holes, each
// triangulated (ear clipping after bridging holes) and every triangle cut into 3 bilinear quads.
bool build_polygons(const std::vector<int>& nloops, const std::vector<int>& nverts,
                    const std::vector<int>& verts, const std::vector<V3>& P,
                    const std::shared_ptr<const PrimitiveInfo>& info, uint32_t object,
                    uint64_t& seq, std::vector<PrimitivePtr>& out, std::string* error);
// Deformation motion: `samples[k]` are the pieces one request built for motion time times[k]
// (same request, same topology). Returns sample 0's pieces carrying every sample's surface, or
// false (with `error`) when the samples do not match.
bool merge_motion(const std::vector<float>& times, std::vector<std::vector<PrimitivePtr>>& samples,
                  std::vector<PrimitivePtr>& out, std::string* error);
void build_quadric(const QuadricParams& q, const std::shared_ptr<const PrimitiveInfo>& info,
                   uint32_t object, uint64_t& seq, std::vector<PrimitivePtr>& out);
}  // namespace dice::detail
