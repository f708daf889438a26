// The .slc loader: the documented example loads; every kind of bad input is a located error.
#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <sstream>

#include "test_util.h"

using namespace slander;
using slander::test::load;
using slander::test::load_errors;

namespace {

std::string doc_example() { return slander::test::bytecode_doc_example(); }

const char* kSmall = R"(SLC 1
surface small
param uniform float Kd 0.5
global varying color Ci
temp varying color $t0
.code
.main
.loc "small.sl" 3 5
mov Ci Kd
)";

}  // namespace

TEST(SlanderLoader, DocumentedExampleLoads) {
  std::string text = doc_example();
  ASSERT_FALSE(text.empty());
  auto p = load(text, "example.slc");
  ASSERT_TRUE(p);
  EXPECT_EQ(p->name(), "example");
  EXPECT_EQ(p->type(), ShaderType::Surface);
  EXPECT_EQ(p->code().size(), 21u);
  EXPECT_EQ(p->main_begin(), 1);
  ASSERT_EQ(p->parameters().size(), 3u);
  const Symbol& kh = p->symbols()[p->parameters()[1]];
  EXPECT_EQ(kh.name, "Kh");
  EXPECT_EQ(kh.init_begin, 0);
  EXPECT_EQ(kh.init_end, 1);
  EXPECT_EQ(p->location_text(14), "example.sl:16:18");
  EXPECT_EQ(p->location_text(11), "example.sl:15:5");
  EXPECT_EQ(p->location_text(0), "example.sl:7:40");
}

TEST(SlanderLoader, LineTableBinarySearch) {
  auto p = load(doc_example());
  ASSERT_TRUE(p);
  // every pc maps to the last .loc at or before it
  EXPECT_EQ(p->location(6).line, 4);
  EXPECT_EQ(p->location(7).line, 11);
  EXPECT_EQ(p->location(20).line, 18);
  auto pcs = p->pcs_for_line("example.sl", 16);
  ASSERT_EQ(pcs.size(), 1u);
  EXPECT_EQ(pcs[0], 13);
}

TEST(SlanderLoader, UnknownOpcodeIsLocated) {
  std::string t = kSmall;
  t += "frobnicate Ci Kd\n";
  std::string err = load_errors(t, "bad.slc");
  EXPECT_NE(err.find("bad.slc:10:1: error: unknown opcode 'frobnicate'"), std::string::npos) << err;
  EXPECT_NE(err.find("frobnicate Ci Kd\n^"), std::string::npos) << err;
}

TEST(SlanderLoader, BadHeaderAndVersion) {
  EXPECT_NE(load_errors("hello\n").find("expected the header 'SLC 1'"), std::string::npos);
  EXPECT_NE(load_errors("SLC 7\nsurface x\n.code\n").find("unsupported .slc version '7'"), std::string::npos);
  EXPECT_NE(load_errors("").find("empty file"), std::string::npos);
}

TEST(SlanderLoader, UnknownSymbolAndOperandCount) {
  std::string t = kSmall;
  t += "add Ci Kd\n";
  EXPECT_NE(load_errors(t).find("too few operands for 'add'"), std::string::npos);
  std::string t2 = kSmall;
  t2 += "mov Ci nothere\n";
  EXPECT_NE(load_errors(t2).find("test.slc:10:8: error: unknown symbol 'nothere'"), std::string::npos);
  std::string t3 = kSmall;
  t3 += "mov Ci Kd Kd\n";
  EXPECT_NE(load_errors(t3).find("too many operands"), std::string::npos);
}

TEST(SlanderLoader, TypeMismatchHasNoKernel) {
  std::string t = R"(SLC 1
surface s
global varying color Ci
global varying point P
temp varying float $f
const uniform string $s "x"
.code
.main
dot $f Ci $s
)";
  std::string err = load_errors(t);
  EXPECT_NE(err.find("no 'dot' kernel for these operand types"), std::string::npos) << err;
}

TEST(SlanderLoader, UniformDestinationOfVaryingValue) {
  std::string t = R"(SLC 1
surface s
global varying float s
temp uniform float $u
.code
.main
mov $u s
)";
  EXPECT_NE(load_errors(t).find("uniform destination '$u' with a varying operand"), std::string::npos);
}

// Legal (docs/bytecode.md "Storage"): the uniform is written when any point runs the write.
TEST(SlanderLoader, UniformLocalWrittenUnderVaryingIf) {
  std::string t = R"(SLC 1
surface s
global varying float s
local uniform float x
temp varying float $c
const uniform float $one 1
.code
.main
gt $c s $one
if $c 3 3
mov x $one
)";
  EXPECT_TRUE(slander::test::load(t) != nullptr);
}

TEST(SlanderLoader, LabelsMustNest) {
  std::string base = R"(SLC 1
surface s
global varying float s
temp varying float $c
const uniform float $one 1
.code
.main
gt $c s $one
)";
  EXPECT_NE(load_errors(base + "if $c 9 3\n").find("label 9 is outside"), std::string::npos);
  EXPECT_NE(load_errors(base + "if $c 2 1\nmov $c $one\n").find("does not nest"), std::string::npos);
  EXPECT_NE(load_errors(base + "break 1\n").find("break 1 but only 0 enclosing loop(s)"), std::string::npos);
  EXPECT_NE(load_errors(base + "return\n").find("return outside an inlined function"), std::string::npos);
  EXPECT_NE(load_errors(base + "if $c x 3\n").find("expected a label"), std::string::npos);
}

TEST(SlanderLoader, SymbolTableErrors) {
  EXPECT_NE(load_errors("SLC 1\nsurface s\nglobal varying float P\n.code\n").find("global 'P' must be varying point"), std::string::npos);
  EXPECT_NE(load_errors("SLC 1\nsurface s\nglobal varying float Q\n.code\n").find("not a predefined global"), std::string::npos);
  EXPECT_NE(load_errors("SLC 1\nsurface s\nconst uniform float c\n.code\n").find("has no value"), std::string::npos);
  EXPECT_NE(load_errors("SLC 1\nsurface s\nlocal uniform color c 1 2\n.code\n").find("expected 3 value(s)"), std::string::npos);
  EXPECT_NE(load_errors("SLC 1\nsurface s\nlocal uniform float[0] a\n.code\n").find("bad array length"), std::string::npos);
  EXPECT_NE(load_errors("SLC 1\nsurface s\nlocal uniform float a\nlocal uniform float a\n.code\n").find("declared twice"), std::string::npos);
  EXPECT_NE(load_errors("SLC 1\nsurface s\nconst uniform string c \"abc\n.code\n").find("unterminated string"), std::string::npos);
}

TEST(SlanderLoader, CallIsCheckedAgainstBuiltinsDef) {
  std::string t = R"(SLC 1
surface s
global varying point P
temp varying float $f
temp varying color $c
.code
.main
)";
  auto p = load(t + "call noise_fp $f P\n");
  EXPECT_TRUE(p);
  EXPECT_NE(load_errors(t + "call noise_fq $f P\n").find("unknown built-in function 'noise_fq'"), std::string::npos);
  EXPECT_NE(load_errors(t + "call noise_fp $c P\n").find("destination '$c' is color"), std::string::npos);
  EXPECT_NE(load_errors(t + "call noise_fp $f\n").find("expected 1 argument(s)"), std::string::npos);
}

TEST(SlanderLoader, DisassemblyShowsTypesAndLocations) {
  auto p = load(doc_example());
  ASSERT_TRUE(p);
  std::string d = p->disassemble();
  EXPECT_NE(d.find("example.sl:16:18"), std::string::npos) << d;
  EXPECT_NE(d.find("call noise_fp $t5(vf) $t4(vp)"), std::string::npos) << d;
  EXPECT_NE(d.find("loop $t3(uf) 13 16 17"), std::string::npos) << d;
}

TEST(SlanderLoader, RandomCorruptionNeverCrashes) {
  std::string base = doc_example();
  std::mt19937 rng(1234);
  for (int iter = 0; iter < 400; ++iter) {
    std::string t = base;
    int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits; ++e) {
      std::size_t pos = rng() % t.size();
      switch (rng() % 4) {
        case 0: t[pos] = static_cast<char>(rng() % 128); break;
        case 1: t.erase(pos, 1 + rng() % 8); break;
        case 2: t.insert(pos, std::to_string(rng() % 100)); break;
        default: t.insert(pos, " \"");
      }
    }
    CollectingSink sink;
    auto p = load_slc_text(t, "fuzz.slc", sink);
    if (!p) {
      EXPECT_GT(sink.errors(), 0);
    }
  }
}

TEST(SlanderLoader, VariableScopesAreLoadedAndChecked) {
  auto p = load(doc_example());
  ASSERT_TRUE(p);
  ASSERT_EQ(p->var_scopes().size(), 1u);  // .var x t 5 7: the formal x of half(t)
  const VarScope& v = p->var_scopes()[0];
  EXPECT_EQ(v.name, "x");
  EXPECT_EQ(p->symbols()[v.symbol].name, "t");
  EXPECT_EQ(v.begin, 5);
  EXPECT_EQ(v.end, 7);
  std::string small = kSmall;
  auto with = [&](const std::string& line) {
    std::string t = small;
    t.insert(t.find(".main"), line + "\n");
    return t;
  };
  EXPECT_TRUE(load(with(".var k Kd 0 1")));
  EXPECT_NE(load_errors(with(".var k nosuch 0 1")).find("unknown symbol 'nosuch'"), std::string::npos);
  EXPECT_NE(load_errors(with(".var k Kd 0 9")).find("outside the code"), std::string::npos);
  EXPECT_NE(load_errors(with(".var k Kd 1 0")).find("outside the code"), std::string::npos);
  EXPECT_NE(load_errors(with(".var k Kd")).find("expected '.var NAME SYMBOL BEGIN END'"), std::string::npos);
}

TEST(SlanderLoader, DtimeNeedsTheShaderLineFlag) {
  const std::string body = R"(global varying point P
local varying vector d
.code
.main
call Dtime_vp d P
)";
  auto p = load("SLC 1\nsurface ok dtime\n" + body);
  ASSERT_TRUE(p);
  EXPECT_TRUE(p->uses_dtime());
  EXPECT_FALSE(load(kSmall)->uses_dtime());
  EXPECT_NE(load_errors("SLC 1\nsurface bad\n" + body).find("test.slc:7:1: error: Dtime is called but the shader line (line 2) does not carry the 'dtime' flag"), std::string::npos);
  EXPECT_NE(load_errors("SLC 1\nsurface bad dtim\n" + body).find("test.slc:2:13: error: unknown shader-line flag 'dtim'"), std::string::npos);
}
