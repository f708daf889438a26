// Camera: screen window defaults, projections, raster mapping and crop rounding.
#include <gtest/gtest.h>

#include "dice/camera.h"

using namespace dice;

TEST(DiceCamera, DefaultScreenWindowFollowsFrameAspect) {
  CameraOptions o;
  o.xres = 400, o.yres = 200;
  Camera c(o);
  EXPECT_FLOAT_EQ(c.screen_left(), -2.0f);
  EXPECT_FLOAT_EQ(c.screen_right(), 2.0f);
  EXPECT_FLOAT_EQ(c.screen_bottom(), -1.0f);
  EXPECT_FLOAT_EQ(c.screen_top(), 1.0f);
  o.xres = 200, o.yres = 400;
  Camera t(o);
  EXPECT_FLOAT_EQ(t.screen_left(), -1.0f);
  EXPECT_FLOAT_EQ(t.screen_top(), 2.0f);
}

// RISpec §4.1.1: a frame aspect ratio unlike the Format's fits the picture into the display's
// upper left corner (as Pixie does; the conformance pack's camera/perspective scene).
TEST(DiceCamera, FrameAspectRatioFitsThePictureTopLeft) {
  CameraOptions o;
  o.xres = 320, o.yres = 240;
  o.frame_aspect = 2.0f;
  Camera wide(o);
  EXPECT_EQ(wide.picture_width(), 320);
  EXPECT_EQ(wide.picture_height(), 160);
  EXPECT_FLOAT_EQ(wide.screen_left(), -2.0f);
  EXPECT_FLOAT_EQ(wide.screen_top(), 1.0f);
  V3 corner = wide.to_raster(V3(2, -1, 1));  // bottom right of the screen window
  EXPECT_NEAR(corner.x, 320.0f, 1e-3f);
  EXPECT_NEAR(corner.y, 160.0f, 1e-3f);
  o.frame_aspect = 1.0f;
  Camera tall(o);
  EXPECT_EQ(tall.picture_width(), 240);
  EXPECT_EQ(tall.picture_height(), 240);
  o.frame_aspect = 320.0f / 240.0f;
  Camera same(o);
  EXPECT_EQ(same.picture_width(), 320);
  EXPECT_EQ(same.picture_height(), 240);
}

TEST(DiceCamera, PerspectiveMapsFovEdgeToImageEdge) {
  CameraOptions o;
  o.xres = o.yres = 100;
  o.projection = ProjectionKind::Perspective;
  o.fov = 90;
  Camera c(o);
  V3 centre = c.to_raster(V3(0, 0, 5));
  EXPECT_NEAR(centre.x, 50.0f, 1e-4f);
  EXPECT_NEAR(centre.y, 50.0f, 1e-4f);
  // tan(45°) = 1: x = z is the right edge, y = z the top edge (raster y grows downwards).
  V3 edge = c.to_raster(V3(5, 5, 5));
  EXPECT_NEAR(edge.x, 100.0f, 1e-3f);
  EXPECT_NEAR(edge.y, 0.0f, 1e-3f);
  V3 back = c.from_raster(edge.x, edge.y, 5);
  EXPECT_NEAR(back.x, 5.0f, 1e-4f);
  EXPECT_NEAR(back.y, 5.0f, 1e-4f);
}

TEST(DiceCamera, RasterMatricesAgreeWithDirectMapping) {
  CameraOptions o;
  o.xres = 320, o.yres = 240;
  o.projection = ProjectionKind::Perspective;
  o.fov = 40;
  Camera c(o);
  V3 p(0.3f, -0.7f, 4.0f), viaM;
  c.camera_to_raster().multVecMatrix(p, viaM);
  V3 direct = c.to_raster(p);
  EXPECT_NEAR(viaM.x, direct.x, 1e-3f);
  EXPECT_NEAR(viaM.y, direct.y, 1e-3f);
  V3 ndc;
  c.camera_to_ndc().multVecMatrix(p, ndc);
  EXPECT_NEAR(ndc.x * 320, direct.x, 1e-3f);
}

TEST(DiceCamera, OrthographicUsesScreenWindow) {
  CameraOptions o;
  o.xres = o.yres = 10;
  o.screen_window_set = true;
  o.screen[0] = 0, o.screen[1] = 10, o.screen[2] = 0, o.screen[3] = 10;
  Camera c(o);
  V3 r = c.to_raster(V3(2.5f, 7.5f, 1));
  EXPECT_FLOAT_EQ(r.x, 2.5f);
  EXPECT_FLOAT_EQ(r.y, 2.5f);
}

TEST(DiceCamera, CropWindowRoundsAsRISpec) {
  CameraOptions o;
  o.xres = 100, o.yres = 50;
  o.crop[0] = 0.25f, o.crop[1] = 0.755f, o.crop[2] = 0.1f, o.crop[3] = 0.5f;
  Camera c(o);
  EXPECT_EQ(c.crop_x0(), 25);
  EXPECT_EQ(c.crop_x1(), 76);  // last = ceil(75.5 - 1) = 75, half-open 76
  EXPECT_EQ(c.crop_y0(), 5);
  EXPECT_EQ(c.crop_y1(), 25);
}
