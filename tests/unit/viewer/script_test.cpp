#include "viewer/script.h"

#include <gtest/gtest.h>

using namespace buffy::viewer;

TEST(Viewer, ScriptParsesEveryCommand) {
  const char* text =
      "# a comment\n"
      "render\n"
      "pick 10 20\n"
      "break 12\n"
      "break 14 if Nn.x > 0\n"
      "continue\nstep\nstepi\nnext\nfinish\n"
      "inspect Ci\n"
      "inspect s 0 1\n"
      "screenshot out.png   # trailing comment\n"
      "state out.json\n"
      "quit\n";
  std::string error;
  auto cmds = parse_script(text, "t.script", error);
  ASSERT_TRUE(cmds) << error;
  ASSERT_EQ(cmds->size(), 14u);
  EXPECT_EQ((*cmds)[0].op, ScriptOp::Render);
  EXPECT_EQ((*cmds)[0].line, 2);
  EXPECT_EQ((*cmds)[1].op, ScriptOp::Pick);
  EXPECT_EQ((*cmds)[1].x, 10);
  EXPECT_EQ((*cmds)[1].y, 20);
  EXPECT_EQ((*cmds)[2].target_line, 12);
  EXPECT_TRUE((*cmds)[2].name.empty());
  EXPECT_EQ((*cmds)[3].target_line, 14);
  EXPECT_EQ((*cmds)[3].name, "Nn.x > 0");
  EXPECT_EQ((*cmds)[9].name, "Ci");
  EXPECT_FALSE((*cmds)[9].fixed_range);
  EXPECT_TRUE((*cmds)[10].fixed_range);
  EXPECT_FLOAT_EQ((*cmds)[10].hi, 1.0f);
  EXPECT_EQ((*cmds)[11].path, "out.png");
  EXPECT_EQ((*cmds)[13].op, ScriptOp::Quit);
}

TEST(Viewer, ScriptUnknownCommandIsAnErrorWithItsLine) {
  std::string error;
  auto cmds = parse_script("render\n  frobnicate 3\n", "s.txt", error);
  EXPECT_FALSE(cmds);
  EXPECT_EQ(error, "s.txt:2:3: error: unknown command 'frobnicate'\n  frobnicate 3\n  ^");
}

TEST(Viewer, ScriptBadArgumentsAreErrors) {
  std::string error;
  EXPECT_FALSE(parse_script("pick 10\n", "s", error));
  EXPECT_NE(error.find("usage: pick X Y"), std::string::npos);
  EXPECT_FALSE(parse_script("pick 10 y\n", "s", error));
  EXPECT_NE(error.find("expected an integer, found 'y'"), std::string::npos);
  EXPECT_FALSE(parse_script("break\n", "s", error));
  EXPECT_FALSE(parse_script("break 3 when x\n", "s", error));
  EXPECT_FALSE(parse_script("step 3\n", "s", error));
  EXPECT_FALSE(parse_script("screenshot\n", "s", error));
  EXPECT_FALSE(parse_script("inspect a 0\n", "s", error));
}

TEST(Viewer, ScriptEmptyIsFine) {
  std::string error;
  auto cmds = parse_script("", "s", error);
  ASSERT_TRUE(cmds);
  EXPECT_TRUE(cmds->empty());
}

TEST(Viewer, ScriptAliasAndRangeCommands) {
  std::string error;
  auto cmds = parse_script("alias Ci * 2\nrange x -0.5 0.5\nrange x\nspectrum s.png\noverlay alias\n", "s", error);
  ASSERT_TRUE(cmds) << error;
  ASSERT_EQ(cmds->size(), 5u);
  EXPECT_EQ((*cmds)[0].op, ScriptOp::Alias);
  EXPECT_EQ((*cmds)[0].name, "Ci * 2");
  EXPECT_EQ((*cmds)[1].op, ScriptOp::Range);
  EXPECT_TRUE((*cmds)[1].fixed_range);
  EXPECT_FLOAT_EQ((*cmds)[1].lo, -0.5f);
  EXPECT_FLOAT_EQ((*cmds)[1].hi, 0.5f);
  EXPECT_FALSE((*cmds)[2].fixed_range);
  EXPECT_EQ((*cmds)[3].path, "s.png");
  EXPECT_FALSE(parse_script("alias\n", "s", error));
  EXPECT_NE(error.find("usage: alias EXPR"), std::string::npos);
  EXPECT_FALSE(parse_script("range x 1\n", "s", error));
  EXPECT_FALSE(parse_script("range x 1 0\n", "s", error));
  EXPECT_NE(error.find("LO must not exceed HI"), std::string::npos);
  EXPECT_FALSE(parse_script("range x a 1\n", "s", error));
  EXPECT_FALSE(parse_script("spectrum\n", "s", error));
}
