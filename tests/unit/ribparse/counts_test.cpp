// The storage-class count rules of every primitive (RISpec §5): for each one, a parameter of
// each class with the right number of values is accepted, one value fewer is rejected (the
// primitive is dropped) and one value more is truncated with a warning.
#include <gtest/gtest.h>

#include "test_util.h"

namespace {

struct Case {
  const char* prim;  // the primitive with its topology and positions
  size_t uniform, varying, vertex, facevarying;
};

// Appends one float parameter of class `cls` with `n` values.
std::string with_param(const Case& c, const char* cls, size_t n) {
  std::string v;
  for (size_t i = 0; i < n; ++i) v += i ? " 0" : "0";
  return std::string("WorldBegin\n") + c.prim + " \"" + cls + " float q\" [" + v + "]\nWorldEnd\n";
}

std::string pts(size_t n) {
  std::string s = "\"P\" [";
  for (size_t i = 0; i < n; ++i) s += i ? " 0 0 0" : "0 0 0";
  return s + "]";
}

}  // namespace

TEST(RibCounts, EveryClassOfEveryPrimitive) {
  std::vector<std::string> storage;  // keeps the generated primitive strings alive
  storage.push_back("Polygon " + pts(5));
  storage.push_back("GeneralPolygon [4 3] " + pts(7));
  storage.push_back("PointsPolygons [3 4] [0 1 2 0 2 3 4] " + pts(5));
  storage.push_back("PointsGeneralPolygons [2 1] [4 3 3] [0 1 2 3 4 5 6 0 1 2] " + pts(7));
  storage.push_back("Patch \"bilinear\" " + pts(4));
  storage.push_back("Patch \"bicubic\" " + pts(16));
  storage.push_back("PatchMesh \"bilinear\" 3 \"nonperiodic\" 4 \"periodic\" " + pts(12));
  storage.push_back("PatchMesh \"bicubic\" 7 \"nonperiodic\" 4 \"nonperiodic\" " + pts(28));
  storage.push_back("PatchMesh \"bicubic\" 6 \"periodic\" 4 \"nonperiodic\" " + pts(24));
  storage.push_back("NuPatch 4 3 [0 0 0 1 2 2 2] 0 2 3 2 [0 0 1 2 2] 0 2 " + pts(12));
  storage.push_back("SubdivisionMesh \"catmull-clark\" [4 3] [0 1 2 3 1 4 2] [] [] [] [] " +
                    pts(5));
  storage.push_back("Points " + pts(6));
  storage.push_back("Curves \"cubic\" [4 7] \"nonperiodic\" " + pts(11));
  storage.push_back("Curves \"cubic\" [6] \"periodic\" " + pts(6));
  storage.push_back("Curves \"linear\" [3 2] \"nonperiodic\" " + pts(5));
  storage.push_back("Curves \"linear\" [3] \"periodic\" " + pts(3));
  storage.push_back("Sphere 1 -1 1 360");
  storage.push_back("Torus 1 0.5 0 360 360");
  storage.push_back(
      "Blobby 2 [1001 0 1001 0 0 2 0 1] [1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1] []");
  const Case cases[] = {
      {storage[0].c_str(), 1, 5, 5, 5},
      {storage[1].c_str(), 1, 7, 7, 7},
      {storage[2].c_str(), 2, 5, 5, 7},
      {storage[3].c_str(), 2, 7, 7, 10},
      {storage[4].c_str(), 1, 4, 4, 4},
      {storage[5].c_str(), 1, 4, 16, 4},
      {storage[6].c_str(), 2 * 4, 3 * 4, 12, 3 * 4},    // u: 2 patches, v periodic: 4
      {storage[7].c_str(), 2 * 1, 3 * 2, 28, 3 * 2},    // (7-4)/3+1 = 2 patches in u
      {storage[8].c_str(), 2 * 1, 2 * 2, 24, 2 * 2},    // periodic u: 6/3 = 2
      {storage[9].c_str(), 2 * 2, 3 * 3, 12, 3 * 3},    // segments (1+4-3)(1+3-2)
      {storage[10].c_str(), 2, 5, 5, 7},
      {storage[11].c_str(), 1, 6, 6, 6},
      {storage[12].c_str(), 2, 2 + 3, 11, 2 + 3},       // cubic step 3: 1 and 2 segments
      {storage[13].c_str(), 1, 2, 6, 2},                // periodic: 6/3 segments
      {storage[14].c_str(), 2, 3 + 2, 5, 3 + 2},
      {storage[15].c_str(), 1, 3, 3, 3},
      {storage[16].c_str(), 1, 4, 4, 4},
      {storage[17].c_str(), 1, 4, 4, 4},
      {storage[18].c_str(), 1, 2, 2, 2},
  };
  for (const Case& c : cases) {
    const std::pair<const char*, size_t> classes[] = {{"constant", 1},
                                                      {"uniform", c.uniform},
                                                      {"varying", c.varying},
                                                      {"vertex", c.vertex},
                                                      {"facevarying", c.facevarying}};
    for (auto [cls, n] : classes) {
      auto good = ribtest::cat(with_param(c, cls, n));
      EXPECT_TRUE(good.ok) << c.prim << " " << cls << " " << n << "\n" << good.diags;
      EXPECT_EQ(good.diags, "") << c.prim << " " << cls << " " << n;
      auto bad = ribtest::cat(with_param(c, cls, n - 1));
      EXPECT_FALSE(bad.ok) << c.prim << " " << cls << " " << n - 1;
      EXPECT_NE(bad.diags.find("expected " + std::to_string(n) + " ("), std::string::npos)
          << bad.diags;
      EXPECT_EQ(bad.out.find(" q\""), std::string::npos) << "the primitive is dropped";
      // Extra values: a warning, and the primitive keeps the values it needs.
      auto extra = ribtest::cat(with_param(c, cls, n + 1));
      EXPECT_TRUE(extra.ok) << c.prim << " " << cls << " " << n + 1 << "\n" << extra.diags;
      EXPECT_NE(extra.diags.find("warning: " + std::string(c.prim).substr(0, std::string(c.prim).find(' ')) +
                                 ": parameter \"q\" has " + std::to_string(n + 1) + " values, expected " +
                                 std::to_string(n) + ": the extra values are ignored"),
                std::string::npos)
          << extra.diags;
      EXPECT_EQ(extra.out, good.out) << c.prim << " " << cls;
    }
  }
}

TEST(RibCounts, CurvesFollowTheVStepOfBasis) {
  auto r = ribtest::cat("WorldBegin\nBasis \"bezier\" 3 \"b-spline\" 1\n"
                        "Curves \"cubic\" [5] \"nonperiodic\" " + pts(5) +
                        " \"varying float w\" [1 2 3]\nWorldEnd\n");
  EXPECT_TRUE(r.ok) << r.diags;  // b-spline: (5-4)/1+1 = 2 segments, 3 varying values
}

TEST(RibCounts, BasisStepIsRestoredByAttributeEnd) {
  auto r = ribtest::cat("WorldBegin\nAttributeBegin\nBasis \"b-spline\" 1 \"b-spline\" 1\n"
                        "AttributeEnd\nCurves \"cubic\" [5] \"nonperiodic\" " + pts(5) +
                        "\nWorldEnd\n");
  EXPECT_FALSE(r.ok);  // back to bezier (step 3): 5 vertices do not fit
}

TEST(RibCounts, IndicesAreRangeChecked) {
  auto r = ribtest::cat("WorldBegin\nPointsPolygons [3] [0 1 -1] " + pts(3) + "\nWorldEnd\n");
  EXPECT_NE(r.diags.find("vertex index -1 (entry 2) is out of range"), std::string::npos);
  r = ribtest::cat("WorldBegin\nSubdivisionMesh \"catmull-clark\" [3] [0 1 2] [\"crease\"] [2 1] "
                   "[0 9] [2] " + pts(3) + "\nWorldEnd\n");
  EXPECT_NE(r.diags.find("crease index 9 (entry 1) is out of range"), std::string::npos);
  r = ribtest::cat("WorldBegin\nBlobby 1 [1001 0 0 2 0 5] [1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1] []\n"
                   "WorldEnd\n");
  EXPECT_NE(r.diags.find("code entry 6: operand 5 does not name an earlier instruction"), std::string::npos) << r.diags;
}

TEST(RibCounts, SubdivisionMeshWithoutTagArrays) {
  auto r = ribtest::cat("WorldBegin\nSubdivisionMesh \"catmull-clark\" [4] [0 1 2 3] " + pts(4) +
                        "\nWorldEnd\n");
  EXPECT_TRUE(r.ok) << r.diags;
}

TEST(RibCounts, BillionVertexCountsAreErrorsNotAllocations) {
  // Issue 9's absurd sizes: a count of 10^9 vertices (or 10^9 x 10^9 patches) against a handful
  // of values is reported and the primitive dropped; nothing is sized from the count first (the
  // ASan build of this test would fail on a 4-GB allocation).
  const std::string big = "1000000000";
  const std::vector<std::string> prims = {
      "GeneralPolygon [" + big + "] " + pts(3),
      "PointsPolygons [" + big + "] [0 1 2] " + pts(3),
      "PointsGeneralPolygons [1] [" + big + "] [0 1 2] " + pts(3),
      "PatchMesh \"bilinear\" " + big + " \"nonperiodic\" " + big + " \"nonperiodic\" " + pts(4),
      "PatchMesh \"bicubic\" " + big + " \"periodic\" " + big + " \"periodic\" " + pts(16),
      "NuPatch " + big + " 2 [0 0 1 1] 0 1 2 2 [0 0 1 1] 0 1 \"Pw\" [0 0 0 1 1 0 0 1 0 1 0 1 1 1 0 1]",
      "Curves \"linear\" [" + big + "] \"nonperiodic\" " + pts(2),
      "Curves \"cubic\" [" + big + " " + big + "] \"periodic\" " + pts(4),
      "SubdivisionMesh \"catmull-clark\" [" + big + "] [0 1 2 3] " + pts(4),
      "SubdivisionMesh \"catmull-clark\" [4] [0 1 2 3] [\"crease\"] [" + big + " 0] [0 1] [] " + pts(4),
      "Blobby " + big + " [1001 0] [1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1] []",
      "TrimCurve [" + big + "] [2] [0 0 1 1] [0] [1] [2] [0 1] [0 1] [1 1]",
  };
  for (const std::string& prim : prims) {
    SCOPED_TRACE(prim);
    auto r = ribtest::cat("WorldBegin\n" + prim + "\nWorldEnd\n");
    EXPECT_FALSE(r.ok) << r.diags;
    EXPECT_GE(r.errors, 1u) << r.diags;
    const std::string name = prim.substr(0, prim.find(' '));
    EXPECT_EQ(r.out.find(name), std::string::npos) << r.out;  // dropped, not half-written
  }
}
