// Displays: request parsing, quantization, files written through OpenImageIO and read back,
// the framebuffer driver, crop windows, and concurrent bucket writes.
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <filesystem>
#include <thread>

#include "dice/output/display.h"
#include "dice/output/framebuffer.h"
#include "dice/output/sample_buffer.h"
#include "test_grid.h"

namespace fs = std::filesystem;
using dice::DisplayRequest;

namespace {

DisplayRequest request(std::string name, std::string type, std::string mode) {
  DisplayRequest d;
  d.name = std::move(name);
  d.type = std::move(type);
  d.mode = std::move(mode);
  return d;
}

fs::path temp_dir() {
  fs::path p = fs::temp_directory_path() /
               ("buffy_dice_output_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
                "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
  fs::create_directories(p);
  return p;
}

// A 4x3 framebuffer with known values: r = x/4, g = y/3, b = 0.5, a = 1, z = 1 + x, id = 10 + x,
// AOV "s" = x + y, AOV "N" = (x, y, 1).
dice::Framebuffer make_fb(const dice::HiderOptions& o) {
  dice::Framebuffer fb(o, {{"s", 1}, {"N", 3}});
  dice::PixelBlock block;
  block.rect = fb.data_window();
  const size_t n = size_t(block.width() * block.height());
  block.r.resize(n);
  block.g.resize(n);
  block.b.resize(n);
  block.a.resize(n);
  block.z.resize(n);
  block.id.resize(n);
  block.aov = {{std::vector<float>(n)}, {std::vector<float>(n), std::vector<float>(n), std::vector<float>(n)}};
  for (int y = block.rect.y0; y < block.rect.y1; ++y)
    for (int x = block.rect.x0; x < block.rect.x1; ++x) {
      const size_t i = block.index(x, y);
      block.r[i] = float(x) / 4.0f;
      block.g[i] = float(y) / 3.0f;
      block.b[i] = 0.5f;
      block.a[i] = 1.0f;
      block.z[i] = 1.0f + float(x);
      block.id[i] = 10u + unsigned(x);
      block.aov[0][0][i] = float(x + y);
      block.aov[1][0][i] = float(x);
      block.aov[1][1][i] = float(y);
      block.aov[1][2][i] = 1.0f;
    }
  fb.write_block(block);
  return fb;
}

dice::HiderOptions small_options() {
  dice::HiderOptions o;
  o.xres = 4;
  o.yres = 3;
  o.quantize_rgba.dither = 0.0f;
  return o;
}

std::vector<float> read_float(const std::string& path, OIIO::ImageSpec& spec) {
  auto in = OIIO::ImageInput::open(path);
  EXPECT_TRUE(in) << OIIO::geterror();
  if (!in) return {};
  spec = in->spec();
  std::vector<float> px(size_t(spec.width * spec.height * spec.nchannels));
  EXPECT_TRUE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, px.data()));
  return px;
}

}  // namespace

TEST(DiceOutput, DisplayDriverComesFromTypeOrExtension) {
  std::string err;
  DisplayRequest d = request("+out.exr", "file", "rgba");
  ASSERT_TRUE(dice::resolve_display(d, nullptr, err)) << err;
  EXPECT_TRUE(d.additional);
  EXPECT_EQ(d.name, "out.exr");
  EXPECT_EQ(d.driver, dice::DisplayDriver::openexr);
  EXPECT_EQ(d.file_name, "out.exr");
  ASSERT_EQ(d.channels.size(), 4u);
  EXPECT_EQ(d.channels[3].name, "A");

  d = request("picture", "file", "rgb");
  ASSERT_TRUE(dice::resolve_display(d, nullptr, err));
  EXPECT_EQ(d.driver, dice::DisplayDriver::tiff);
  EXPECT_EQ(d.file_name, "picture.tif");

  d = request("shot.png", "PNG", "rgbaz");
  ASSERT_TRUE(dice::resolve_display(d, nullptr, err));
  EXPECT_EQ(d.driver, dice::DisplayDriver::png);
  EXPECT_EQ(d.channels.size(), 5u);

  d = request("live", "framebuffer", "rgb");
  ASSERT_TRUE(dice::resolve_display(d, nullptr, err));
  EXPECT_EQ(d.driver, dice::DisplayDriver::framebuffer);
  EXPECT_EQ(d.file_name, "live.tif");

  d = request("x.gif", "gif", "rgb");
  EXPECT_FALSE(dice::resolve_display(d, nullptr, err));
  EXPECT_NE(err.find("unknown display type \"gif\""), std::string::npos) << err;
}

TEST(DiceOutput, DepthMapDisplaysKeepOnlyTheDepth) {
  std::string err;
  DisplayRequest d = request("light.z", "zfile", "rgbz");
  ASSERT_TRUE(dice::resolve_display(d, nullptr, err)) << err;
  EXPECT_EQ(d.driver, dice::DisplayDriver::zfile);
  EXPECT_EQ(d.file_name, "light.z");
  ASSERT_EQ(d.channels.size(), 1u);
  EXPECT_EQ(d.channels[0].kind, dice::DisplayChannel::Kind::z);

  d = request("sun", "shadow", "z");
  ASSERT_TRUE(dice::resolve_display(d, nullptr, err)) << err;
  EXPECT_EQ(d.driver, dice::DisplayDriver::shadow);
  EXPECT_EQ(d.file_name, "sun.shad");

  d = request("light.z", "zfile", "rgba");
  EXPECT_FALSE(dice::resolve_display(d, nullptr, err));
  EXPECT_NE(err.find("its mode needs \"z\""), std::string::npos) << err;
}

TEST(DiceOutput, DisplayModesNameChannelsAndAovs) {
  std::string err;
  auto lookup = [](std::string_view name) { return name == "Cdiff" ? 3 : (name == "mask" ? 1 : 0); };
  DisplayRequest d = request("aov.exr", "openexr", "rgba,N,s,Cdiff,mask,id");
  ASSERT_TRUE(dice::resolve_display(d, lookup, err)) << err;
  std::vector<std::string> names;
  for (const auto& c : d.channels) names.push_back(c.name);
  const std::vector<std::string> expect = {"R", "G", "B", "A", "N.x", "N.y", "N.z", "s",
                                           "Cdiff.r", "Cdiff.g", "Cdiff.b", "mask", "id"};
  EXPECT_EQ(names, expect);
  ASSERT_EQ(d.aovs.size(), 4u);
  EXPECT_EQ(d.aovs[0].name, "N");
  EXPECT_EQ(d.aovs[0].components, 3);
  EXPECT_EQ(d.aovs[3].components, 1);

  DisplayRequest e = request("other.tif", "tiff", "N");
  ASSERT_TRUE(dice::resolve_display(e, lookup, err));
  const auto aovs = dice::aovs_for_displays({d, e});
  EXPECT_EQ(aovs.size(), 4u);  // N only once

  DisplayRequest bad = request("bad.tif", "tiff", "rgb,foo");
  EXPECT_FALSE(dice::resolve_display(bad, lookup, err));
  EXPECT_NE(err.find("unknown output variable \"foo\""), std::string::npos) << err;
}

TEST(DiceOutput, QuantizeFollowsTheSpecFormula) {
  const dice::Quantize q8{255, 0, 255, 0.5f};
  EXPECT_EQ(dice::quantize_value(0.5f, q8, 0.0f), 128.0f);  // round(127.5)
  EXPECT_EQ(dice::quantize_value(0.5f, q8, -1.0f), 127.0f);
  EXPECT_EQ(dice::quantize_value(2.0f, q8, 0.0f), 255.0f);  // clamped to max
  EXPECT_EQ(dice::quantize_value(-1.0f, q8, 0.0f), 0.0f);
  EXPECT_EQ(dice::quantize_value(std::nanf(""), q8, 0.0f), 0.0f);
  const dice::Quantize q16{65535, 0, 65535, 0.0f};
  EXPECT_EQ(dice::quantize_value(0.25f, q16, 0.7f), std::round(65535.0f * 0.25f));
  const dice::Quantize qf{0, 0, 0, 0.0f};
  EXPECT_EQ(dice::quantize_value(3.25f, qf, 1.0f), 3.25f);
  // Dither noise is deterministic and within [-1, 1].
  double sum = 0;
  for (int i = 0; i < 1000; ++i) {
    const float n = dice::dither_noise(i, 3, 0, 0);
    ASSERT_GE(n, -1.0f);
    ASSERT_LE(n, 1.0f);
    sum += n;
  }
  EXPECT_NEAR(sum / 1000.0, 0.0, 0.1);
  EXPECT_EQ(dice::dither_noise(5, 6, 1, 2), dice::dither_noise(5, 6, 1, 2));
}

TEST(DiceOutput, WritesEightBitTiffThroughOpenImageIO) {
  const fs::path dir = temp_dir();
  dice::Framebuffer fb = make_fb(small_options());
  std::string err;
  DisplayRequest d = request("rgba.tif", "tiff", "rgba");
  ASSERT_TRUE(dice::resolve_display(d, nullptr, err));
  std::vector<std::string> errors;
  ASSERT_TRUE(dice::write_display(fb, d, nullptr, [&](const std::string& m) { errors.push_back(m); },
                                  dir.string()));
  OIIO::ImageSpec spec;
  const std::vector<float> px = read_float((dir / "rgba.tif").string(), spec);
  EXPECT_EQ(spec.format, OIIO::TypeDesc::UINT8);
  ASSERT_EQ(spec.nchannels, 4);
  ASSERT_EQ(spec.width, 4);
  // Pixel (3, 2): r = 0.75 -> round(191.25) = 191; g = 2/3 -> 170.
  const size_t i = (2 * 4 + 3) * 4;
  EXPECT_NEAR(px[i + 0], 191.0f / 255.0f, 1e-6f);
  EXPECT_NEAR(px[i + 1], 170.0f / 255.0f, 1e-6f);
  EXPECT_NEAR(px[i + 3], 1.0f, 1e-6f);
  EXPECT_TRUE(errors.empty());
}

TEST(DiceOutput, WritesFloatDepthSixteenBitAndAovs) {
  const fs::path dir = temp_dir();
  dice::HiderOptions o = small_options();
  o.quantize_rgba = {65535, 0, 65535, 0.0f};
  dice::Framebuffer fb = make_fb(o);
  std::string err;
  auto write = [&](DisplayRequest d) {
    EXPECT_TRUE(dice::resolve_display(d, nullptr, err)) << err;
    EXPECT_TRUE(dice::write_display(fb, d, nullptr, [&](const std::string& m) { err = m; }, dir.string()))
        << err;
  };
  write(request("depth.exr", "openexr", "z"));
  write(request("c16.png", "png", "rgb"));
  write(request("normal.exr", "exr", "N,s"));
  OIIO::ImageSpec spec;
  std::vector<float> z = read_float((dir / "depth.exr").string(), spec);
  ASSERT_EQ(spec.nchannels, 1);
  EXPECT_FLOAT_EQ(z[2], 3.0f);  // z = 1 + x at x = 2
  std::vector<float> c = read_float((dir / "c16.png").string(), spec);
  EXPECT_EQ(spec.format, OIIO::TypeDesc::UINT16);
  EXPECT_NEAR(c[3 * 1 + 0], 0.25f, 1.0f / 65535.0f);
  std::vector<float> n = read_float((dir / "normal.exr").string(), spec);
  ASSERT_EQ(spec.nchannels, 4);
  // OpenEXR keeps channels by name (readers may reorder them), so look them up by name.
  const size_t i = (1 * 4 + 2) * 4;  // pixel (2, 1)
  EXPECT_FLOAT_EQ(n[i + size_t(spec.channelindex("N.x"))], 2.0f);
  EXPECT_FLOAT_EQ(n[i + size_t(spec.channelindex("N.y"))], 1.0f);
  EXPECT_FLOAT_EQ(n[i + size_t(spec.channelindex("N.z"))], 1.0f);
  EXPECT_FLOAT_EQ(n[i + size_t(spec.channelindex("s"))], 3.0f);
}

TEST(DiceOutput, ObjectIdsAreWrittenExactlyAsUint32) {
  const fs::path dir = temp_dir();
  dice::Framebuffer fb = make_fb(small_options());
  std::string err;
  DisplayRequest d = request("ids.tif", "tiff", "id");
  ASSERT_TRUE(dice::resolve_display(d, nullptr, err));
  ASSERT_TRUE(dice::write_display(fb, d, nullptr, [&](const std::string& m) { err = m; }, dir.string()))
      << err;
  auto in = OIIO::ImageInput::open((dir / "ids.tif").string());
  ASSERT_TRUE(in);
  EXPECT_EQ(in->spec().format, OIIO::TypeDesc::UINT32);
  std::vector<std::uint32_t> ids(12);
  ASSERT_TRUE(in->read_image(0, 0, 0, 1, OIIO::TypeDesc::UINT32, ids.data()));
  EXPECT_EQ(ids[3], 13u);
  EXPECT_EQ(ids[4], 10u);
  // PNG cannot hold them: a clear error, no file.
  DisplayRequest p = request("ids.png", "png", "id");
  ASSERT_TRUE(dice::resolve_display(p, nullptr, err));
  err.clear();
  EXPECT_FALSE(dice::write_display(fb, p, nullptr, [&](const std::string& m) { err = m; }, dir.string()));
  EXPECT_NE(err.find("32-bit"), std::string::npos) << err;
}

TEST(DiceOutput, UnwritablePathIsAnErrorNotACrash) {
  dice::Framebuffer fb = make_fb(small_options());
  std::string err;
  DisplayRequest d = request("/nonexistent_dir_buffy/x.tif", "tiff", "rgba");
  ASSERT_TRUE(dice::resolve_display(d, nullptr, err));
  err.clear();
  EXPECT_FALSE(dice::write_display(fb, d, nullptr, [&](const std::string& m) { err = m; }));
  EXPECT_NE(err.find("cannot write /nonexistent_dir_buffy/x.tif"), std::string::npos) << err;
  // An AOV the frame did not render.
  DisplayRequest e = request("t.tif", "tiff", "Ci");
  ASSERT_TRUE(dice::resolve_display(e, nullptr, err));
  err.clear();
  EXPECT_FALSE(dice::write_display(fb, e, nullptr, [&](const std::string& m) { err = m; }, temp_dir().string()));
  EXPECT_NE(err.find("\"Ci\" was not rendered"), std::string::npos) << err;
}

TEST(DiceOutput, FramebufferDisplayGoesToTheViewerOrToAFile) {
  const fs::path dir = temp_dir();
  dice::Framebuffer fb = make_fb(small_options());
  std::string err;
  DisplayRequest d = request("live", "framebuffer", "rgba");
  ASSERT_TRUE(dice::resolve_display(d, nullptr, err));
  int calls = 0;
  ASSERT_TRUE(dice::write_display(
      fb, d, [&](const dice::Framebuffer& f, const DisplayRequest& r) { calls += (&f == &fb && r.name == "live"); },
      nullptr, dir.string()));
  EXPECT_EQ(calls, 1);
  EXPECT_FALSE(fs::exists(dir / "live.tif"));
  ASSERT_TRUE(dice::write_display(fb, d, nullptr, nullptr, dir.string()));  // headless
  EXPECT_TRUE(fs::exists(dir / "live.tif"));
}

TEST(DiceOutput, CropWindowRoundsLikeTheSpecAndSetsTheDataWindow) {
  const dice::PixelRect r = dice::crop_window_pixels(640, 480, 0.25f, 0.75f, 0.0f, 0.5f);
  EXPECT_EQ(r.x0, 160);
  EXPECT_EQ(r.x1, 480);  // last pixel ceil(480 - 1) = 479
  EXPECT_EQ(r.y0, 0);
  EXPECT_EQ(r.y1, 240);
  // Inexact RIB floats: 0.15 * 160 is 24 in exact arithmetic, 24.000001 in float.
  const dice::PixelRect inexact = dice::crop_window_pixels(160, 120, 0.15f, 0.85f, 0.2f, 0.8f);
  EXPECT_EQ(inexact.x0, 24);
  EXPECT_EQ(inexact.x1, 136);
  EXPECT_EQ(inexact.y0, 24);
  EXPECT_EQ(inexact.y1, 96);
  const dice::PixelRect tiny = dice::crop_window_pixels(10, 10, 0.33f, 0.34f, 0.0f, 1.0f);
  EXPECT_EQ(tiny.x0, 4);
  EXPECT_GE(tiny.x1, tiny.x0);

  const fs::path dir = temp_dir();
  dice::HiderOptions o = small_options();
  o.crop = {1, 1, 3, 3};
  dice::Framebuffer fb = make_fb(o);
  EXPECT_EQ(fb.width(), 2);
  EXPECT_EQ(fb.height(), 2);
  EXPECT_FLOAT_EQ(fb.rgba_at(2, 1)[0], 0.5f);
  std::string err;
  DisplayRequest d = request("crop.tif", "tiff", "rgba");
  ASSERT_TRUE(dice::resolve_display(d, nullptr, err));
  ASSERT_TRUE(dice::write_display(fb, d, nullptr, nullptr, dir.string()));
  OIIO::ImageSpec spec;
  read_float((dir / "crop.tif").string(), spec);
  EXPECT_EQ(spec.width, 2);
  EXPECT_EQ(spec.x, 1);
  EXPECT_EQ(spec.y, 1);
  EXPECT_EQ(spec.full_width, 4);
}

TEST(DiceOutput, FramebufferAcceptsConcurrentDisjointBuckets) {
  dice::HiderOptions o;
  o.xres = 64;
  o.yres = 48;
  o.xsamples = o.ysamples = 2;
  dice::Framebuffer fb(o, {});
  std::vector<dice::PixelRect> seen;
  std::mutex m;
  fb.set_bucket_callback([&](const dice::Framebuffer&, const dice::PixelRect& r) {
    std::lock_guard<std::mutex> lock(m);
    seen.push_back(r);
  });
  dice_test::OwnedGrid g = dice_test::OwnedGrid::rect(-1, -1, 65, 49, 1.0f, 2, 2, {0.2f, 0.4f, 0.6f}, {1, 1, 1}, 3);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      dice::SampleBuffer sb(o, {});
      dice::PixelBlock scratch;
      for (int b = t; b < 12; b += 4) {
        const int bx = (b % 4) * 16, by = (b / 4) * 16;
        sb.reset({bx, by, bx + 16, by + 16});
        sb.insert(g.view());
        dice::finish_bucket(sb, nullptr, fb, scratch);
      }
    });
  for (auto& th : threads) th.join();
  EXPECT_EQ(seen.size(), 12u);
  EXPECT_EQ(fb.buckets_done(), 12);
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x) {
      ASSERT_NEAR(fb.rgba_at(x, y)[1], 0.4f, 1e-5f);
      ASSERT_EQ(fb.id_at(x, y), 3u);
    }
}

TEST(DiceOutput, ImagerHookRunsAfterExposure) {
  dice::HiderOptions o;
  o.xres = o.yres = 4;
  o.gain = 2.0f;
  dice::Framebuffer fb(o, {});
  dice::SampleBuffer sb(o, {});
  sb.reset({0, 0, 4, 4});
  dice_test::OwnedGrid g = dice_test::OwnedGrid::rect(-2, -2, 6, 6, 1.0f, 2, 2, {0.25f, 0.25f, 0.25f}, {1, 1, 1});
  sb.insert(g.view());
  dice::PixelBlock scratch;
  float seen = -1;
  dice::finish_bucket(sb, [&](dice::PixelBlock& b) {
    seen = b.r[0];
    for (float& v : b.b) v = 1.0f - v;
  }, fb, scratch);
  EXPECT_NEAR(seen, 0.5f, 1e-5f);
  EXPECT_NEAR(fb.rgba_at(1, 1)[2], 0.5f, 1e-5f);
}
