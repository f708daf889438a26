// The camera and the RenderMan coordinate systems.
//
// Conventions (RISpec 3.2.1 §4.1.1): row vectors, p' = p * M (Imath's convention). Camera space is
// left-handed, +z forward, +y up. The projection maps camera space to screen space; the screen
// window maps screen space to NDC ([0,1]², y down) and NDC to raster (pixels). The CTM at
// WorldBegin is world→camera. Every space the shading language knows is reachable from here:
// "camera" (also "current" for shading), "world", "screen", "NDC", "raster"; "object" and
// "shader" belong to each primitive and shader instance, named spaces to the Scene.
#pragma once

#include <Imath/ImathBox.h>
#include <Imath/ImathMatrix.h>
#include <Imath/ImathVec.h>

#include <cmath>
#include <limits>
#include <vector>

#include "dice/output/hider_options.h"

namespace dice {

using M44 = Imath::M44f;
using V3 = Imath::V3f;
using V2 = Imath::V2f;
using Box3 = Imath::Box3f;
using Box2 = Imath::Box2f;

// The bound of a box's eight corners carried through m (projective matrices too); empty stays
// empty.
inline Box3 transform_box(const Box3& b, const M44& m) {
  Box3 out;
  if (b.isEmpty()) return out;
  for (int i = 0; i < 8; ++i) {
    V3 c((i & 1) ? b.max.x : b.min.x, (i & 2) ? b.max.y : b.min.y, (i & 4) ? b.max.z : b.min.z), r;
    m.multVecMatrix(c, r);
    out.extendBy(r);
  }
  return out;
}

enum class ProjectionKind { Orthographic, Perspective };

// A half-space to keep: points p with dot(p - point, normal) > 0 are removed (camera space).
struct ClipPlane {
  V3 point;
  V3 normal;
};

// The options that define the camera, as given in RIB (before defaults are resolved).
struct CameraOptions {
  int xres = 640, yres = 480;
  float pixel_aspect = 1.0f;
  float frame_aspect = -1.0f;                // <= 0: derived from the format
  bool screen_window_set = false;
  float screen[4] = {-1, 1, -1, 1};          // left right bottom top
  float crop[4] = {0, 1, 0, 1};              // xmin xmax ymin ymax (NDC fractions)
  ProjectionKind projection = ProjectionKind::Orthographic;
  float fov = 90.0f;                         // degrees, perspective only
  float near_clip = 1e-10f, far_clip = 1e30f;
  M44 world_to_camera;                       // the CTM at WorldBegin
  std::vector<ClipPlane> clip_planes;        // camera space
  // DepthOfField fstop focallength focaldistance (fstop infinite: a pinhole camera).
  float fstop = std::numeric_limits<float>::infinity();
  float focal_length = 1.0f, focal_distance = 1.0f;
  // Shutter open close (equal: no motion blur).
  float shutter_open = 0.0f, shutter_close = 0.0f;
};

// The resolved camera: every transform between the standard spaces, and the pixel window.
class Camera {
 public:
  Camera() { resolve(CameraOptions{}); }
  explicit Camera(const CameraOptions& o) { resolve(o); }

  const CameraOptions& options() const { return opt_; }
  int xres() const { return opt_.xres; }
  int yres() const { return opt_.yres; }
  bool perspective() const { return opt_.projection == ProjectionKind::Perspective; }
  float near_clip() const { return opt_.near_clip; }
  // Perspective pieces reaching nearer than this cannot be projected and are eye-split; ones wholly
  // beyond it are diced even when they straddle the near plane (the hider clips their samples).
  float eye_split_plane() const { return 0.5f * opt_.near_clip; }
  float far_clip() const { return opt_.far_clip; }
  // The screen window actually used (defaults resolved from the frame aspect ratio).
  float screen_left() const { return screen_[0]; }
  float screen_right() const { return screen_[1]; }
  float screen_bottom() const { return screen_[2]; }
  float screen_top() const { return screen_[3]; }
  // Pixels rendered: [crop_x0, crop_x1) × [crop_y0, crop_y1) (RISpec crop rounding).
  int crop_x0() const { return crop_px_[0]; }
  int crop_x1() const { return crop_px_[1]; }
  int crop_y0() const { return crop_px_[2]; }
  int crop_y1() const { return crop_px_[3]; }
  // The picture's pixels, [0, picture_width) × [0, picture_height): the whole raster unless a
  // FrameAspectRatio that differs from the Format's shape fits a smaller picture into its upper
  // left corner (RISpec §4.1.1: "the image will be fitted into the display"); the rest stays empty.
  int picture_width() const { return picture_px_[0]; }
  int picture_height() const { return picture_px_[1]; }

  // Transforms between spaces (row-vector matrices).
  const M44& world_to_camera() const { return opt_.world_to_camera; }
  const M44& camera_to_world() const { return camera_to_world_; }
  const M44& camera_to_screen() const { return camera_to_screen_; }
  const M44& screen_to_ndc() const { return screen_to_ndc_; }
  const M44& ndc_to_raster() const { return ndc_to_raster_; }
  M44 camera_to_raster() const { return camera_to_screen_ * screen_to_ndc_ * ndc_to_raster_; }
  M44 camera_to_ndc() const { return camera_to_screen_ * screen_to_ndc_; }

  // Camera-space point → raster x, y and camera depth z. For perspective, z must be > 0.
  V3 to_raster(const V3& p) const {
    float x = p.x, y = p.y;
    if (perspective()) {
      float iz = 1.0f / p.z;
      x *= iz * persp_scale_;
      y *= iz * persp_scale_;
    }
    return V3((x - screen_[0]) * raster_sx_, (screen_[3] - y) * raster_sy_, p.z);
  }
  // Raster x, y at camera depth z back to camera space (the inverse of to_raster).
  V3 from_raster(float rx, float ry, float z) const;

  // Raster bound of a camera-space box (all z must be >= near clip for perspective).
  Box2 raster_bound(const Box3& camera_box) const;
  // Raster pixel size of a camera-space length at depth z (for dicing rates): pixels per unit.
  float pixels_per_unit(float z) const;

  // Depth of field (thin lens, perspective only). The lens has diameter A = focallength/fstop;
  // a point at depth z is imaged as a disk whose diameter on the film (at the focal length) is
  // the thin-lens circle of confusion c = A f |z - D| / (z (D - f)). In raster pixels its radius
  // is coc_scale_x() * |1/D - 1/z| (coc_scale_y() vertically): the scale is
  // (A/2) (D / (D - f)) times the pixels per unit of screen at unit depth.
  bool depth_of_field() const { return dof_; }
  float coc_scale_x() const { return coc_sx_; }
  float coc_scale_y() const { return coc_sy_; }
  float coc_radius(float z) const {
    return dof_ && z > 0 ? coc_sx_ * std::fabs(1.0f / opt_.focal_distance - 1.0f / z) : 0.0f;
  }
  // A camera-space clipping plane as the hider tests it per sample (raster x, y and depth).
  RasterClipPlane raster_clip_plane(const ClipPlane& p) const;
  // The options the hider takes from the camera: shutter, lens, clipping planes.
  void fill_hider_options(HiderOptions& h) const;

 private:
  void resolve(const CameraOptions& o);

  CameraOptions opt_;
  float screen_[4] = {-1, 1, -1, 1};
  int crop_px_[4] = {0, 640, 0, 480};
  int picture_px_[2] = {640, 480};
  float persp_scale_ = 1.0f;            // 1 / tan(fov/2)
  float raster_sx_ = 1, raster_sy_ = 1; // screen → raster scale
  bool dof_ = false;
  float coc_sx_ = 0, coc_sy_ = 0;
  M44 camera_to_world_, camera_to_screen_, screen_to_ndc_, ndc_to_raster_;
};

}  // namespace dice
