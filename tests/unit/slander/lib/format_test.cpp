// printf/format golden strings, including SL's %c %p %m, width/precision, '*', and faults.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "lib/sl_format.h"

namespace sl = slander::lib;
using FV = sl::FormatValue;

namespace {
std::string fmt(std::string_view pattern, std::vector<FV> args, std::vector<std::string>* faults = nullptr) {
  return sl::sl_format(pattern, args, [&](std::string_view m) {
    if (faults) faults->emplace_back(m);
  });
}
}  // namespace

TEST(SlanderLibFormat, FloatsLikeC) {
  EXPECT_EQ(fmt("x=%f", {FV::of_float(1.5f)}), "x=1.500000");
  EXPECT_EQ(fmt("%.2f|%8.3f|%-8.1f|%+g", {FV::of_float(3.14159f), FV::of_float(2.5f), FV::of_float(-1.25f),
                                          FV::of_float(7.0f)}),
            "3.14|   2.500|-1.2    |+7");
  EXPECT_EQ(fmt("%e %g %G", {FV::of_float(1234.5f), FV::of_float(0.0001f), FV::of_float(1e20f)}),
            "1.234500e+03 0.0001 1E+20");
  EXPECT_EQ(fmt("%d %i %05d %x %o", {FV::of_float(3.9f), FV::of_float(-3.9f), FV::of_float(42),
                                     FV::of_float(255), FV::of_float(8)}),
            "3 -3 00042 ff 10");
  EXPECT_EQ(fmt("100%% sure", {}), "100% sure");
  EXPECT_EQ(fmt("%*.*f", {FV::of_float(7), FV::of_float(1), FV::of_float(2.25f)}), "    2.2");
}

TEST(SlanderLibFormat, TriplesAndMatricesPrintTheirComponents) {
  EXPECT_EQ(fmt("P=%p", {FV::of_triple({1, 2.5f, -3})}), "P=1.000000 2.500000 -3.000000");
  EXPECT_EQ(fmt("[%.1c]", {FV::of_triple({1, 0.5f, 0})}), "[1.0 0.5 0.0]");
  EXPECT_EQ(fmt("%.0m", {FV::of_matrix(Imath::M44f())}), "1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1");
  EXPECT_EQ(fmt("%.1p", {FV::of_float(2)}), "2.0 2.0 2.0");  // a float promotes
  EXPECT_EQ(fmt("%.1f", {FV::of_triple({1, 2, 3})}), "1.0 2.0 3.0");
}

TEST(SlanderLibFormat, Strings) {
  EXPECT_EQ(fmt("<%s> <%6s> <%-6s> <%.2s>", {FV::of_string("ab"), FV::of_string("ab"), FV::of_string("ab"),
                                             FV::of_string("abcdef")}),
            "<ab> <    ab> <ab    > <ab>");
  EXPECT_EQ(fmt("%s", {FV::of_float(0.5f)}), "0.5");
  EXPECT_EQ(sl::sl_concat(std::vector<std::string_view>{"tex", "/", "wood", ".tx"}), "tex/wood.tx");
  EXPECT_EQ(sl::sl_concat(std::vector<std::string_view>{}), "");
}

TEST(SlanderLibFormat, FaultsAreReportedAndOutputStaysDefined) {
  std::vector<std::string> faults;
  EXPECT_EQ(fmt("a %f b %f", {FV::of_float(1)}, &faults), "a 1.000000 b <missing>");
  EXPECT_EQ(faults.size(), 1u);
  faults.clear();
  EXPECT_EQ(fmt("%q %f", {FV::of_float(1)}, &faults), "%q 1.000000");
  EXPECT_EQ(faults.size(), 1u);
  faults.clear();
  EXPECT_EQ(fmt("%f", {FV::of_string("oops")}, &faults), "oops");
  EXPECT_EQ(faults.size(), 1u);
  faults.clear();
  EXPECT_EQ(fmt("%f", {FV::of_float(1), FV::of_float(2)}, &faults), "1.000000");
  EXPECT_EQ(faults.size(), 1u);
  faults.clear();
  EXPECT_EQ(fmt("50%", {}, &faults), "50%");
  EXPECT_EQ(faults.size(), 1u);
  faults.clear();
  // A hostile width is clamped, not allocated.
  const std::string wide = fmt("%999999999f", {FV::of_float(1)}, &faults);
  EXPECT_LE(wide.size(), 1100u);
  EXPECT_EQ(faults.size(), 1u);
  EXPECT_EQ(fmt("%d", {FV::of_float(std::nanf(""))}), "0");
  EXPECT_EQ(fmt("%d", {FV::of_float(1e30f)}), "9223372036854775807");
}

TEST(SlanderLibFormat, RandomPatternsNeverCrash) {
  const char alphabet[] = "%%%fdgsxpcm.*-+ #0123456789lhq";
  std::uint32_t state = 99;
  const std::vector<FV> args = {FV::of_float(1.5f), FV::of_triple({1, 2, 3}), FV::of_string("s"),
                                FV::of_matrix(Imath::M44f()), FV::of_float(-1e30f)};
  for (int k = 0; k < 3000; ++k) {
    std::string pattern;
    state = state * 1664525U + 1013904223U;
    const int len = 1 + static_cast<int>((state >> 16) % 16);
    for (int c = 0; c < len; ++c) {
      state = state * 1664525U + 1013904223U;
      pattern += alphabet[(state >> 16) % (sizeof alphabet - 1)];
    }
    const std::string out = sl::sl_format(pattern, args);
    EXPECT_LT(out.size(), 64u * 1024u) << pattern;
  }
}
