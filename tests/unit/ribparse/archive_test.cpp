// ReadArchive: search path relative to the including file, Option "searchpath" "archive",
// cycle detection, the nesting-depth limit, inline archives, and pass-through when not expanding.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "ribparse/parser.h"
#include "test_util.h"

using ribtest::write_text;

namespace {

struct Run {
  std::string out, diags;
  bool ok;
};

Run parse_file(const std::string& path, ribparse::ParseOptions o = {}) {
  std::ostringstream os;
  ribparse::CollectingSink sink;
  bool ok;
  {
    ribparse::RibWriter w(os);
    ok = ribparse::parse_file(path, w, sink, o);
  }
  return {os.str(), sink.text(), ok};
}

}  // namespace

TEST(RibArchive, RelativeToIncludingFileAndSearchPath) {
  std::string d = ribtest::temp_dir("search");
  std::filesystem::create_directories(d + "/sub");
  std::filesystem::create_directories(d + "/lib");
  write_text(d + "/main.rib", "WorldBegin\nReadArchive \"sub/a.rib\"\nWorldEnd\n");
  // a.rib lives in sub/; it names b.rib relative to itself, and c.rib through the search path.
  write_text(d + "/sub/a.rib",
             "Sphere 1 -1 1 360\nReadArchive \"b.rib\"\nReadArchive \"c.rib\"\n");
  write_text(d + "/sub/b.rib", "Disk 0 1 360\n");
  write_text(d + "/lib/c.rib", "Cone 1 1 360\n");
  ribparse::ParseOptions o;
  o.archive_search_path = {d + "/lib"};
  auto r = parse_file(d + "/main.rib", o);
  EXPECT_TRUE(r.ok) << r.diags;
  EXPECT_EQ(r.out,
            "WorldBegin\n  Sphere 1 -1 1 360\n  Disk 0 1 360\n  Cone 1 1 360\nWorldEnd\n");
}

TEST(RibArchive, SearchPathOptionWithAmpersand) {
  std::string d = ribtest::temp_dir("option");
  std::filesystem::create_directories(d + "/models");
  write_text(d + "/main.rib",
             "Option \"searchpath\" \"archive\" \"models:&\"\nWorldBegin\n"
             "ReadArchive \"m.rib\"\nWorldEnd\n");
  write_text(d + "/models/m.rib", "Torus 1 0.2 0 360 360\n");
  auto r = parse_file(d + "/main.rib");
  EXPECT_TRUE(r.ok) << r.diags;
  EXPECT_NE(r.out.find("Torus 1 0.2 0 360 360"), std::string::npos);
}

TEST(RibArchive, MissingArchiveIsAnErrorAndParsingGoesOn) {
  std::string d = ribtest::temp_dir("missing");
  write_text(d + "/main.rib", "WorldBegin\nReadArchive \"nope.rib\"\nSphere 1 -1 1 360\nWorldEnd\n");
  auto r = parse_file(d + "/main.rib");
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.diags, d + "/main.rib:2:1: error: ReadArchive: cannot find archive 'nope.rib'\n"
                         "ReadArchive \"nope.rib\"\n^\n");
  EXPECT_NE(r.out.find("Sphere"), std::string::npos);
}

TEST(RibArchive, CycleIsDetected) {
  std::string d = ribtest::temp_dir("cycle");
  write_text(d + "/a.rib", "ReadArchive \"b.rib\"\n");
  write_text(d + "/b.rib", "Sphere 1 -1 1 360\nReadArchive \"a.rib\"\n");
  write_text(d + "/main.rib", "WorldBegin\nReadArchive \"a.rib\"\nWorldEnd\n");
  auto r = parse_file(d + "/main.rib");
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.diags, d + "/b.rib:2:1: error: ReadArchive: archive 'a.rib' is already being read "
                         "(ReadArchive cycle)\nReadArchive \"a.rib\"\n^\n");
  EXPECT_EQ(r.out, "WorldBegin\n  Sphere 1 -1 1 360\nWorldEnd\n");
}

TEST(RibArchive, DepthLimit) {
  std::string d = ribtest::temp_dir("depth");
  for (int i = 0; i < 12; ++i)
    write_text(d + "/f" + std::to_string(i) + ".rib",
               "ReadArchive \"f" + std::to_string(i + 1) + ".rib\"\n");
  write_text(d + "/f12.rib", "Sphere 1 -1 1 360\n");
  ribparse::ParseOptions o;
  o.max_archive_depth = 5;
  std::ostringstream os;
  ribparse::CollectingSink sink;
  ribparse::RibWriter w(os);
  ribparse::Parser p(w, sink, o);
  p.parse_string("WorldBegin\nReadArchive \"f0.rib\"\nWorldEnd\n", d + "/main.rib");
  EXPECT_EQ(p.error_count(), 1u);
  EXPECT_NE(sink.text().find("archives nested deeper than 5 levels"), std::string::npos);
  o.max_archive_depth = 32;
  auto r = parse_file(d + "/f0.rib", o);
  EXPECT_EQ(r.diags.find("nested deeper"), std::string::npos);
}

TEST(RibArchive, InlineArchivesReplayWhenExpanding) {
  const char* rib =
      "ArchiveBegin \"ball\"\nSphere 1 -1 1 360\nArchiveEnd\n"
      "WorldBegin\nReadArchive \"ball\"\nTranslate 1 0 0\nReadArchive \"ball\"\nWorldEnd\n";
  auto r = ribtest::cat(rib);
  EXPECT_TRUE(r.ok) << r.diags;
  EXPECT_EQ(r.out,
            "WorldBegin\n  Sphere 1 -1 1 360\n  Translate 1 0 0\n  Sphere 1 -1 1 360\nWorldEnd\n");
}

TEST(RibArchive, InlineArchiveErrorsPointIntoTheArchiveBody) {
  const char* rib = "ArchiveBegin \"bad\"\nSphere 1 -1 \"x\" 360\nArchiveEnd\n"
                    "WorldBegin\nReadArchive \"bad\"\nWorldEnd\n";
  auto r = ribtest::cat(rib, {}, {}, "inline.rib");
  EXPECT_EQ(r.diags,
            "inline.rib:2:13: error: Sphere: expected a number for radius zmin zmax thetamax, "
            "found string \"x\"\nSphere 1 -1 \"x\" 360\n            ^\n");
}

TEST(RibArchive, InlineArchiveReadingItselfIsACycle) {
  auto r = ribtest::cat("ArchiveBegin \"loop\"\nReadArchive \"loop\"\nArchiveEnd\n"
                        "ReadArchive \"loop\"\n");
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.diags.find("archive 'loop' reads itself (cycle)"), std::string::npos);
}

TEST(RibArchive, PassThroughWhenNotExpanding) {
  ribparse::ParseOptions o;
  o.expand_archives = false;
  auto r = ribtest::cat("WorldBegin\nReadArchive \"x.rib\"\nWorldEnd\n", o);
  EXPECT_TRUE(r.ok) << r.diags;
  EXPECT_EQ(r.out, "WorldBegin\n  ReadArchive \"x.rib\"\nWorldEnd\n");
}

TEST(RibArchive, GzippedArchive) {
  std::string d = ribtest::temp_dir("gz");
  write_text(d + "/geo.rib.gz", ribtest::gzip("Sphere 1 -1 1 360\n"));
  write_text(d + "/main.rib", "WorldBegin\nReadArchive \"geo.rib.gz\"\nWorldEnd\n");
  auto r = parse_file(d + "/main.rib");
  EXPECT_TRUE(r.ok) << r.diags;
  EXPECT_EQ(r.out, "WorldBegin\n  Sphere 1 -1 1 360\nWorldEnd\n");
}

// The lookup order: the search path, the including file's folder, the current folder; in each
// place the name as written, then with ".rib" added (or removed).
TEST(RibArchive, LookupOrderAndRibSuffix) {
  namespace fs = std::filesystem;
  std::string d = ribtest::temp_dir("order");
  fs::create_directories(d + "/scene");
  fs::create_directories(d + "/lib");
  fs::create_directories(d + "/cwd");
  write_text(d + "/scene/main.rib",
             "Option \"searchpath\" \"archive\" \"../lib:@\"\nWorldBegin\n"
             "ReadArchive \"both\"\nReadArchive \"here.rib\"\nReadArchive \"cwd\"\n"
             "ReadArchive \"std.rib\"\nWorldEnd\n");
  write_text(d + "/lib/both.rib", "Sphere 1 -1 1 360\n");   // search path: wins
  write_text(d + "/scene/both.rib", "Disk 0 1 360\n");
  write_text(d + "/scene/here", "Cone 1 1 360\n");           // ".rib" removed
  write_text(d + "/cwd/cwd.rib", "Torus 1 0.2 0 360 360\n");  // the current folder
  write_text(d + "/std.rib", "Paraboloid 1 0 1 360\n");      // "@": the default path
  fs::path saved = fs::current_path();
  fs::current_path(d + "/cwd");
  ribparse::ParseOptions o;
  o.archive_search_path = {d};
  auto r = parse_file(d + "/scene/main.rib", o);
  fs::current_path(saved);
  EXPECT_TRUE(r.ok) << r.diags;
  EXPECT_EQ(r.out,
            "Option \"searchpath\" \"archive\" [\"../lib:@\"]\nWorldBegin\n  Sphere 1 -1 1 360\n"
            "  Cone 1 1 360\n  Torus 1 0.2 0 360 360\n  Paraboloid 1 0 1 360\nWorldEnd\n");
}

// Windows-made files: backslashes in the search path and in archive names.
TEST(RibArchive, BackslashPaths) {
  std::string d = ribtest::temp_dir("backslash");
  std::filesystem::create_directories(d + "/models/parts");
  std::filesystem::create_directories(d + "/scenes");
  write_text(d + "/scenes/main.rib",
             "Option \"searchpath\" \"archive\" \"..\\models\"\nWorldBegin\n"
             "ReadArchive \"parts\\wheel.rib\"\nReadArchive \"..\\models\\parts\\wheel\"\n"
             "WorldEnd\n");
  write_text(d + "/models/parts/wheel.rib", "Disk 0 1 360\n");
  auto r = parse_file(d + "/scenes/main.rib");
  EXPECT_TRUE(r.ok) << r.diags;
  EXPECT_EQ(r.out, "Option \"searchpath\" \"archive\" [\"../models\"]\nWorldBegin\n"
                   "  Disk 0 1 360\n  Disk 0 1 360\nWorldEnd\n");
  EXPECT_EQ(ribparse::find_archive("..\\models\\parts\\wheel", {}, d + "/scenes"),
            d + "/scenes/../models/parts/wheel.rib");
  EXPECT_EQ(ribparse::expand_search_path("C:\\rib\\lib;&:@", {"prev"}, {"std"}),
            (std::vector<std::string>{"C:/rib/lib", "prev", "std"}));
}

// ReadArchive inside MotionBegin: the archive's requests are the motion's samples.
TEST(RibArchive, ReadArchiveInsideMotionBlock) {
  std::string d = ribtest::temp_dir("motion");
  write_text(d + "/move.rib", "Translate 0 0 0\nTranslate 1 0 0\n");
  write_text(d + "/main.rib",
             "WorldBegin\nMotionBegin [0 1]\nReadArchive \"move.rib\"\nMotionEnd\n"
             "Sphere 1 -1 1 360\nWorldEnd\n");
  auto r = parse_file(d + "/main.rib");
  EXPECT_TRUE(r.ok) << r.diags;
  EXPECT_EQ(r.out, "WorldBegin\n  MotionBegin [0 1]\n    Translate 0 0 0\n    Translate 1 0 0\n"
                   "  MotionEnd\n  Sphere 1 -1 1 360\nWorldEnd\n");
  ribparse::ParseOptions keep;
  keep.expand_archives = false;
  auto kept = parse_file(d + "/main.rib", keep);
  EXPECT_TRUE(kept.ok) << kept.diags;
  EXPECT_NE(kept.out.find("MotionBegin [0 1]\n    ReadArchive \"move.rib\"\n  MotionEnd"),
            std::string::npos)
      << kept.out;
  // The archive's requests are still checked as motion samples.
  write_text(d + "/three.rib", "Translate 0 0 0\nTranslate 1 0 0\nTranslate 2 0 0\n");
  write_text(d + "/bad.rib",
             "WorldBegin\nMotionBegin [0 1]\nReadArchive \"three.rib\"\nMotionEnd\nWorldEnd\n");
  auto bad = parse_file(d + "/bad.rib");
  EXPECT_FALSE(bad.ok);
  EXPECT_NE(bad.diags.find("three.rib:3:1: error: Translate: more requests than the 2 times"),
            std::string::npos)
      << bad.diags;
}
