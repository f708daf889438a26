// Image comparison (the engine of `buffy compare` and the scene suite).
#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>

#include <cmath>
#include <filesystem>

#include "dice/output/image_compare.h"

namespace fs = std::filesystem;

namespace {

std::string write_image(const fs::path& dir, const std::string& name, int w, int h,
                        float (*f)(int, int, int), int nc = 3) {
  OIIO::ImageBuf buf(OIIO::ImageSpec(w, h, nc, OIIO::TypeDesc::FLOAT));
  std::vector<float> px(static_cast<size_t>(nc));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      for (int c = 0; c < nc; ++c) px[size_t(c)] = f(x, y, c);
      buf.setpixel(x, y, px.data(), nc);
    }
  const std::string path = (dir / name).string();
  buf.set_write_format(OIIO::TypeDesc::FLOAT);
  EXPECT_TRUE(buf.write(path)) << buf.geterror();
  return path;
}

fs::path temp_dir() {
  fs::path p = fs::temp_directory_path() /
               ("buffy_compare_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
  fs::create_directories(p);
  return p;
}

float ramp(int x, int y, int c) { return float(x + y + c) / 300.0f; }
float ramp_one_bad(int x, int y, int c) { return (x == 10 && y == 20) ? 1.0f : ramp(x, y, c); }
float ramp_noisy(int x, int y, int c) { return ramp(x, y, c) + ((x + y) % 2 ? 0.01f : -0.01f); }

}  // namespace

TEST(DiceOutput, IdenticalImagesPass) {
  const fs::path dir = temp_dir();
  const std::string a = write_image(dir, "a.exr", 100, 80, ramp);
  const dice::CompareResult r = dice::compare_images(a, a, {});
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_TRUE(r.pass);
  EXPECT_EQ(r.fail_pixels, 0);
  EXPECT_EQ(r.max_error, 0.0);
  EXPECT_TRUE(std::isinf(r.psnr) || r.psnr > 100.0);
}

TEST(DiceOutput, FailPercentDecidesWithOneBadPixel) {
  const fs::path dir = temp_dir();
  const std::string a = write_image(dir, "a.exr", 100, 80, ramp);
  const std::string b = write_image(dir, "b.exr", 100, 80, ramp_one_bad);
  dice::CompareOptions opt;
  dice::CompareResult r = dice::compare_images(a, b, opt);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.fail_pixels, 1);
  EXPECT_NEAR(r.fail_percent, 100.0 / 8000.0, 1e-9);
  EXPECT_TRUE(r.pass);  // 0.0125% <= 0.5%
  EXPECT_EQ(r.max_x, 10);
  EXPECT_EQ(r.max_y, 20);
  opt.failpercent = 0.0f;
  r = dice::compare_images(a, b, opt);
  EXPECT_FALSE(r.pass);
}

TEST(DiceOutput, FailThresholdDecidesWithSmallNoise) {
  const fs::path dir = temp_dir();
  const std::string a = write_image(dir, "a.exr", 64, 64, ramp);
  const std::string b = write_image(dir, "b.exr", 64, 64, ramp_noisy);
  dice::CompareOptions opt;
  opt.failthresh = 0.02f;
  EXPECT_TRUE(dice::compare_images(a, b, opt).pass);
  opt.failthresh = 0.005f;
  const dice::CompareResult r = dice::compare_images(a, b, opt);
  EXPECT_FALSE(r.pass);
  EXPECT_NEAR(r.fail_percent, 100.0, 1e-9);
  EXPECT_NEAR(r.max_error, 0.01, 1e-6);
}

TEST(DiceOutput, CompareReportsBadInputClearly) {
  const fs::path dir = temp_dir();
  const std::string a = write_image(dir, "a.exr", 32, 32, ramp);
  const std::string b = write_image(dir, "b.exr", 32, 16, ramp);
  const std::string c = write_image(dir, "c.exr", 32, 32, ramp, 4);
  dice::CompareResult r = dice::compare_images(a, b, {});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("differ in size"), std::string::npos) << r.error;
  r = dice::compare_images(a, c, {});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("channels"), std::string::npos) << r.error;
  r = dice::compare_images(a, (dir / "missing.exr").string(), {});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("missing.exr"), std::string::npos) << r.error;
}

TEST(DiceOutput, DifferenceImageIsScaledToBeVisible) {
  const fs::path dir = temp_dir();
  const std::string a = write_image(dir, "a.exr", 64, 64, ramp);
  const std::string b = write_image(dir, "b.exr", 64, 64, ramp_noisy);
  dice::CompareOptions opt;
  opt.diff_file = (dir / "diff.png").string();
  const dice::CompareResult r = dice::compare_images(a, b, opt);
  ASSERT_TRUE(r.diff_written) << r.error;
  OIIO::ImageBuf diff(opt.diff_file);
  ASSERT_TRUE(diff.read(0, 0, true, OIIO::TypeDesc::FLOAT));
  float px[3];
  diff.getpixel(5, 5, px, 3);
  EXPECT_NEAR(px[0], 1.0f, 1.0f / 255.0f);  // 0.01 difference scaled to white
}
