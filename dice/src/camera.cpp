// Camera resolution: screen window defaults from the frame aspect ratio, the crop window's pixel
// rounding (RISpec 3.2.1 §4.1.1), and the matrices between camera, screen, NDC and raster.
#include "dice/camera.h"

#include <algorithm>
#include <cmath>

namespace dice {

void Camera::resolve(const CameraOptions& o) {
  opt_ = o;
  opt_.xres = std::max(1, o.xres);
  opt_.yres = std::max(1, o.yres);
  if (!(opt_.pixel_aspect > 0)) opt_.pixel_aspect = 1.0f;
  float aspect = opt_.frame_aspect > 0
                     ? opt_.frame_aspect
                     : float(opt_.xres) * opt_.pixel_aspect / float(opt_.yres);
  if (o.screen_window_set) {
    std::copy(o.screen, o.screen + 4, screen_);
  } else if (aspect >= 1.0f) {
    screen_[0] = -aspect, screen_[1] = aspect, screen_[2] = -1, screen_[3] = 1;
  } else {
    screen_[0] = -1, screen_[1] = 1, screen_[2] = -1 / aspect, screen_[3] = 1 / aspect;
  }
  if (screen_[1] == screen_[0]) screen_[1] = screen_[0] + 1;
  if (screen_[3] == screen_[2]) screen_[3] = screen_[2] + 1;

  // Crop: rxmin = clamp(ceil(xres*xmin)), rxmax = clamp(ceil(xres*xmax - 1)), inclusive.
  auto clampi = [](int v, int lo, int hi) { return std::min(std::max(v, lo), hi); };
  int x0 = clampi(int(std::ceil(opt_.xres * o.crop[0])), 0, opt_.xres - 1);
  int x1 = clampi(int(std::ceil(opt_.xres * o.crop[1] - 1)), 0, opt_.xres - 1);
  int y0 = clampi(int(std::ceil(opt_.yres * o.crop[2])), 0, opt_.yres - 1);
  int y1 = clampi(int(std::ceil(opt_.yres * o.crop[3] - 1)), 0, opt_.yres - 1);
  crop_px_[0] = x0, crop_px_[1] = std::max(x0, x1) + 1;
  crop_px_[2] = y0, crop_px_[3] = std::max(y0, y1) + 1;
  if (o.crop[1] <= o.crop[0]) crop_px_[1] = x0;  // empty crop
  if (o.crop[3] <= o.crop[2]) crop_px_[3] = y0;

  // The picture: the frame aspect ratio's rectangle fitted into the raster, top-left aligned.
  float raster_aspect = float(opt_.xres) * opt_.pixel_aspect / float(opt_.yres);
  picture_px_[0] = opt_.xres, picture_px_[1] = opt_.yres;
  if (opt_.frame_aspect > 0 && std::fabs(opt_.frame_aspect - raster_aspect) > 1e-4f * raster_aspect) {
    if (opt_.frame_aspect > raster_aspect)
      picture_px_[1] = std::max(1, int(std::lround(opt_.xres * opt_.pixel_aspect / opt_.frame_aspect)));
    else
      picture_px_[0] = std::max(1, int(std::lround(opt_.yres * opt_.frame_aspect / opt_.pixel_aspect)));
  }

  float fov = std::clamp(opt_.fov, 1e-3f, 179.99f);
  persp_scale_ = 1.0f / std::tan(fov * float(M_PI) / 360.0f);
  raster_sx_ = float(picture_px_[0]) / (screen_[1] - screen_[0]);
  raster_sy_ = float(picture_px_[1]) / (screen_[3] - screen_[2]);

  // Thin lens: valid only for a finite fstop, positive focal length, and a focal distance
  // beyond the focal length (else the lens cannot focus there); perspective only.
  dof_ = false;
  coc_sx_ = coc_sy_ = 0;
  const float N = opt_.fstop, f = opt_.focal_length, D = opt_.focal_distance;
  if (perspective() && std::isfinite(N) && N > 0 && f > 0 && std::isfinite(f) && D > f &&
      std::isfinite(D)) {
    const float radius = 0.5f * (f / N) * (D / (D - f));
    coc_sx_ = radius * persp_scale_ * raster_sx_;
    coc_sy_ = radius * persp_scale_ * raster_sy_;
    dof_ = coc_sx_ > 0 && std::isfinite(coc_sx_) && std::isfinite(coc_sy_);
    if (!dof_) coc_sx_ = coc_sy_ = 0;
  }

  camera_to_world_ = opt_.world_to_camera.inverse();
  camera_to_screen_ = M44();
  if (perspective()) {
    // Projective: x_s = x*s/z, y_s = y*s/z, z_s = f(z - n) / (z (f - n)) (depth in [0,1]).
    float n = opt_.near_clip, f = std::min(opt_.far_clip, 1e30f);
    float a = f / (f - n), b = -f * n / (f - n);
    camera_to_screen_ = M44(persp_scale_, 0, 0, 0,  //
                            0, persp_scale_, 0, 0,  //
                            0, 0, a, 1,             //
                            0, 0, b, 0);
  }
  // screen → NDC: x_ndc = (x - l)/(r - l), y_ndc = (t - y)/(t - b).
  float l = screen_[0], r = screen_[1], bt = screen_[2], t = screen_[3];
  screen_to_ndc_ = M44(1 / (r - l), 0, 0, 0,   //
                       0, -1 / (t - bt), 0, 0,  //
                       0, 0, 1, 0,              //
                       -l / (r - l), t / (t - bt), 0, 1);
  ndc_to_raster_ = M44(float(picture_px_[0]), 0, 0, 0,  //
                       0, float(picture_px_[1]), 0, 0,  //
                       0, 0, 1, 0,                 //
                       0, 0, 0, 1);
}

V3 Camera::from_raster(float rx, float ry, float z) const {
  float xs = rx / raster_sx_ + screen_[0];
  float ys = screen_[3] - ry / raster_sy_;
  if (perspective()) {
    xs *= z / persp_scale_;
    ys *= z / persp_scale_;
  }
  return V3(xs, ys, z);
}

Box2 Camera::raster_bound(const Box3& b) const {
  Box2 out;
  for (int i = 0; i < 8; ++i) {
    V3 c((i & 1) ? b.max.x : b.min.x, (i & 2) ? b.max.y : b.min.y, (i & 4) ? b.max.z : b.min.z);
    V3 r = to_raster(c);
    out.extendBy(V2(r.x, r.y));
  }
  return out;
}

RasterClipPlane Camera::raster_clip_plane(const ClipPlane& p) const {
  // Camera x = (rx/sx + l) m, y = (t - ry/sy) m with m = z/s (perspective) or 1; substituted
  // into dot(P - point, n): m (nx/sx rx - ny/sy ry + nx l + ny t) + nz z - dot(point, n).
  RasterClipPlane r;
  const V3& n = p.normal;
  const float m = perspective() ? 1.0f / persp_scale_ : 1.0f;
  r.a = n.x / raster_sx_ * m;
  r.b = -n.y / raster_sy_ * m;
  r.c = (n.x * screen_[0] + n.y * screen_[3]) * m;
  r.e = n.z;
  r.d = -(p.point ^ n);
  r.perspective = perspective();
  return r;
}

void Camera::fill_hider_options(HiderOptions& h) const {
  h.shutter_open = opt_.shutter_open;
  h.shutter_close = std::max(opt_.shutter_open, opt_.shutter_close);
  h.dof_kx = coc_sx_;
  h.dof_ky = -coc_sy_;  // raster y grows downwards
  h.dof_inv_focus = dof_ ? 1.0f / opt_.focal_distance : 0.0f;
  h.clip_planes.clear();
  for (const ClipPlane& p : opt_.clip_planes) h.clip_planes.push_back(raster_clip_plane(p));
}

float Camera::pixels_per_unit(float z) const {
  float s = std::max(raster_sx_, raster_sy_);
  return perspective() ? s * persp_scale_ / std::max(z, opt_.near_clip) : s;
}

}  // namespace dice
