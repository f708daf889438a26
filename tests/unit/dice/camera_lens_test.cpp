// The thin-lens camera and the raster form of clipping planes.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "dice/camera.h"

using namespace dice;

TEST(CameraLens, CircleOfConfusionIsTheThinLensFormula) {
  CameraOptions o;
  o.xres = 320, o.yres = 240;
  o.projection = ProjectionKind::Perspective;
  o.fov = 40;
  o.fstop = 2, o.focal_length = 0.5f, o.focal_distance = 6;
  Camera cam(o);
  ASSERT_TRUE(cam.depth_of_field());
  // Film-plane CoC diameter c = A f |z - D| / (z (D - f)), A = f / N; the film at the focal
  // length maps to the screen window through tan(fov/2): screen = film / f / tan(fov/2), and the
  // screen window [-4/3, 4/3] spans 320 pixels.
  const double A = 0.5 / 2, f = 0.5, D = 6;
  const double pixels_per_screen = 320.0 / (2.0 * 4.0 / 3.0);
  for (double z : {1.0, 3.0, 5.9, 6.0, 8.0, 50.0}) {
    const double c = A * f * std::fabs(z - D) / (z * (D - f));
    const double radius = 0.5 * c / f / std::tan(20.0 * M_PI / 180.0) * pixels_per_screen;
    EXPECT_NEAR(cam.coc_radius(float(z)), radius, 1e-4 * (1 + radius)) << z;
  }
  EXPECT_EQ(cam.coc_radius(6.0f), 0.0f);
  HiderOptions h;
  cam.fill_hider_options(h);
  EXPECT_TRUE(h.depth_of_field());
  EXPECT_FLOAT_EQ(h.dof_inv_focus, 1.0f / 6.0f);
}

TEST(CameraLens, PinholeWhenTheLensCannotFocus) {
  CameraOptions o;
  o.projection = ProjectionKind::Perspective;
  o.fstop = 2, o.focal_length = 1, o.focal_distance = 0.5f;  // focus inside the focal length
  EXPECT_FALSE(Camera(o).depth_of_field());
  o.focal_distance = 5;
  o.fstop = std::numeric_limits<float>::infinity();
  EXPECT_FALSE(Camera(o).depth_of_field());
  o.fstop = 4;
  o.projection = ProjectionKind::Orthographic;
  EXPECT_FALSE(Camera(o).depth_of_field());
}

TEST(CameraLens, RasterClipPlaneAgreesWithCameraSpace) {
  for (ProjectionKind kind : {ProjectionKind::Perspective, ProjectionKind::Orthographic}) {
    CameraOptions o;
    o.xres = 200, o.yres = 100;
    o.projection = kind;
    o.fov = 50;
    Camera cam(o);
    ClipPlane p{V3(0.3f, -0.2f, 4.0f), V3(0.6f, 0.3f, -0.74f).normalized()};
    RasterClipPlane r = cam.raster_clip_plane(p);
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> px(0, 200), py(0, 100), pz(1, 9);
    for (int i = 0; i < 200; ++i) {
      const float x = px(rng), y = py(rng), z = pz(rng);
      const V3 c = cam.from_raster(x, y, z);
      const float side = (c - p.point) ^ p.normal;
      if (std::fabs(side) < 1e-3f) continue;
      EXPECT_EQ(r.clips(x, y, z), side > 0) << x << "," << y << "," << z;
    }
  }
}
