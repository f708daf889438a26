// Tokenizer tests: numbers, strings and escapes, arrays, comments, positions, binary tokens.
#include <gtest/gtest.h>

#include <charconv>
#include <cstring>
#include <random>

#include "lexer.h"

using namespace ribparse::detail;

namespace {

std::vector<Token> lex_all(std::string_view text, BinaryTables* tables = nullptr) {
  BinaryTables local;
  Lexer lx(text, tables ? *tables : local, 1 << 20);
  std::vector<Token> out;
  for (int i = 0; i < 10000; ++i) {
    Token t = lx.next();
    if (t.kind == TokKind::End) break;
    out.push_back(t);
  }
  return out;
}

}  // namespace

TEST(RibLexer, IntegersAndFloats) {
  auto t = lex_all("12 -7 +3 0.5 .25 -.5e-3 1E3 3.03 1e38");
  ASSERT_EQ(t.size(), 9u);
  EXPECT_EQ(t[0].kind, TokKind::Int);
  EXPECT_EQ(t[0].ival, 12);
  EXPECT_EQ(t[1].ival, -7);
  EXPECT_EQ(t[2].ival, 3);
  EXPECT_EQ(t[3].kind, TokKind::Float);
  EXPECT_FLOAT_EQ(float(t[3].fval), 0.5f);
  EXPECT_FLOAT_EQ(float(t[4].fval), 0.25f);
  EXPECT_FLOAT_EQ(float(t[5].fval), -0.5e-3f);
  EXPECT_FLOAT_EQ(float(t[6].fval), 1000.f);
  EXPECT_FLOAT_EQ(float(t[7].fval), 3.03f);
  EXPECT_FLOAT_EQ(float(t[8].fval), 1e38f);
}

TEST(RibLexer, InvalidAndOutOfRangeNumbers) {
  auto t = lex_all("01a3 1e39 -1e999 1e-999 - 1.2.3");
  ASSERT_EQ(t.size(), 6u);
  EXPECT_EQ(t[0].kind, TokKind::Error);
  EXPECT_EQ(t[0].message, "invalid number '01a3'");
  EXPECT_EQ(t[1].kind, TokKind::Error);
  EXPECT_EQ(t[1].message, "number '1e39' is out of range");
  EXPECT_EQ(t[2].kind, TokKind::Error);
  EXPECT_EQ(t[3].kind, TokKind::Float);  // underflow is zero
  EXPECT_EQ(t[3].fval, 0.0);
  EXPECT_EQ(t[4].message, "invalid number '-'");
  EXPECT_EQ(t[5].message, "invalid number '1.2.3'");
}

TEST(RibLexer, FastFloatPathMatchesFromChars) {
  std::mt19937 rng(7);
  for (int i = 0; i < 20000; ++i) {
    char buf[64];
    float v = std::uniform_real_distribution<float>(-1000, 1000)(rng);
    int digits = 1 + int(rng() % 8);
    std::snprintf(buf, sizeof buf, "%.*f", digits, double(v));
    double got;
    bool overflow;
    ASSERT_TRUE(parse_float(buf, &got, &overflow)) << buf;
    float expected;
    std::from_chars(buf, buf + std::strlen(buf), expected);
    ASSERT_EQ(float(got), expected) << buf;
  }
}

TEST(RibLexer, StringsAndEscapes) {
  auto t = lex_all(R"("plain" "a\nb\t\\\"q\101" "line\
cont" "unknown\q" "..\..\shaders" "\a\v\'\?")");
  ASSERT_EQ(t.size(), 6u);
  EXPECT_EQ(t[0].str, "plain");
  EXPECT_EQ(t[1].str, "a\nb\t\\\"qA");
  EXPECT_EQ(t[2].str, "linecont");
  // Not a C escape: the backslash stays (Windows paths).
  EXPECT_EQ(t[3].str, "unknown\\q");
  EXPECT_EQ(t[4].str, "..\\..\\shaders");
  EXPECT_EQ(t[5].str, "\a\v'?");
}

TEST(RibLexer, UnterminatedString) {
  auto t = lex_all("Surface \"plastic");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[1].kind, TokKind::Error);
  EXPECT_EQ(t[1].message, "unterminated string");
}

TEST(RibLexer, ArraysRequestsAndPositions) {
  auto t = lex_all("Color [1 0\n  0.5]\n\tSphere");
  ASSERT_EQ(t.size(), 7u);
  EXPECT_EQ(t[0].kind, TokKind::Request);
  EXPECT_EQ(t[0].name, "Color");
  EXPECT_EQ(t[1].kind, TokKind::ArrayBegin);
  EXPECT_EQ(t[1].col, 7);
  EXPECT_EQ(t[4].line, 2);
  EXPECT_EQ(t[4].col, 3);
  EXPECT_EQ(t[5].kind, TokKind::ArrayEnd);
  EXPECT_EQ(t[6].name, "Sphere");
  EXPECT_EQ(t[6].line, 3);
  EXPECT_EQ(t[6].col, 2);
}

TEST(RibLexer, CommentsDroppedStructureCommentsKept) {
  BinaryTables tables;
  Lexer lx("# plain comment\n##RenderMan RIB-Structure 1.1\nWorldBegin # trailing\n", tables, 1000);
  Token& t = lx.next();
  EXPECT_EQ(t.kind, TokKind::Request);
  EXPECT_EQ(t.name, "WorldBegin");
  EXPECT_EQ(lx.next().kind, TokKind::End);
  ASSERT_EQ(lx.structure_comments.size(), 1u);
  EXPECT_EQ(lx.structure_comments[0].text, "RenderMan RIB-Structure 1.1");
  EXPECT_EQ(lx.structure_comments[0].line, 2);
}

TEST(RibLexer, ControlBytesAreErrorsAndAdvance) {
  auto t = lex_all(std::string("Sphere\x01\x02", 8));
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[1].kind, TokKind::Error);
  EXPECT_EQ(t[1].message, "unexpected control character \\001");
}

TEST(RibLexer, BinaryIntegersFixedPointAndStrings) {
  // 0201 0x0200 = 512; 0212 d=2 w=2: 0x0307AE / 65536 = 3.03; 0223 "abc"; 0200 0xff = -1.
  std::string b = "\201\002\000\212\003\007\256\223abc\200\377";
  b = std::string("\201\002\000", 3) + "\212\003\007\256" + "\223abc" + "\200\377";
  auto t = lex_all(b);
  ASSERT_EQ(t.size(), 4u);
  EXPECT_EQ(t[0].kind, TokKind::Int);
  EXPECT_EQ(t[0].ival, 512);
  EXPECT_EQ(t[1].kind, TokKind::Float);
  EXPECT_NEAR(t[1].fval, 3.03, 1e-4);
  EXPECT_EQ(t[2].str, "abc");
  EXPECT_EQ(t[3].ival, -1);
}

TEST(RibLexer, BinaryDefinitionsAndReferences) {
  BinaryTables tables;
  // Define request 7 = "Sides", string token 3 = "lh"; then use both.
  std::string b = std::string("\314\007\225Sides", 8) + "\315\003\222lh" + "\246\007" +
                  "\317\003";
  auto t = lex_all(b, &tables);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].kind, TokKind::Request);
  EXPECT_EQ(t[0].name, "Sides");
  EXPECT_EQ(t[1].kind, TokKind::String);
  EXPECT_EQ(t[1].str, "lh");
}

TEST(RibLexer, BinaryErrors) {
  auto t = lex_all(std::string("\246\011", 2));
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].message, "badripcode: undefined encoded request code 9");
  t = lex_all(std::string("\317\044", 2));
  EXPECT_EQ(t[0].message, "badstringtoken: undefined encoded string 36");
  t = lex_all(std::string("\300", 1));
  EXPECT_EQ(t[0].message, "badtoken: invalid binary token byte \\300");
  t = lex_all(std::string("\310\377\000\000", 4));  // 255 floats announced, 2 bytes present
  EXPECT_EQ(t[0].kind, TokKind::Error);
  t = lex_all(std::string("\244\177\300\000\000", 5));  // NaN
  EXPECT_EQ(t[0].message, "encoded number is NaN");
}

TEST(RibLexer, BinaryFloatArray) {
  std::string b("\310\002\077\200\000\000\300\000\000\000", 10);  // [1 -2]
  auto t = lex_all(b);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].kind, TokKind::FloatArray);
  EXPECT_EQ(t[0].count, 2u);
}
