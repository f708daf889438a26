// match(): POSIX ERE search semantics, and the guarantee that hostile patterns and long subjects
// finish quickly (the Pike VM never backtracks).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "lib/sl_match.h"

namespace sl = slander::lib;

TEST(SlanderLibMatch, SearchesAnywhereUnlessAnchored) {
  EXPECT_EQ(sl::sl_match("wood", "oakwood_planks"), 1.0f);
  EXPECT_EQ(sl::sl_match("^wood", "oakwood"), 0.0f);
  EXPECT_EQ(sl::sl_match("^oak", "oakwood"), 1.0f);
  EXPECT_EQ(sl::sl_match("wood$", "oakwood"), 1.0f);
  EXPECT_EQ(sl::sl_match("oak$", "oakwood"), 0.0f);
  EXPECT_EQ(sl::sl_match("", "anything"), 1.0f);
  EXPECT_EQ(sl::sl_match("^$", ""), 1.0f);
  EXPECT_EQ(sl::sl_match("a", ""), 0.0f);
}

TEST(SlanderLibMatch, EreSyntax) {
  EXPECT_EQ(sl::sl_match("colou?r", "color"), 1.0f);
  EXPECT_EQ(sl::sl_match("colou?r", "colouur"), 0.0f);
  EXPECT_EQ(sl::sl_match("^(ab)+$", "ababab"), 1.0f);
  EXPECT_EQ(sl::sl_match("^(ab)+$", "ababa"), 0.0f);
  EXPECT_EQ(sl::sl_match("^a*b$", "b"), 1.0f);
  EXPECT_EQ(sl::sl_match("^(cat|dog)s?$", "dogs"), 1.0f);
  EXPECT_EQ(sl::sl_match("^(cat|dog)s?$", "cow"), 0.0f);
  EXPECT_EQ(sl::sl_match("^[a-c]+[0-9]$", "abcab7"), 1.0f);
  EXPECT_EQ(sl::sl_match("^[^0-9]+$", "abc"), 1.0f);
  EXPECT_EQ(sl::sl_match("^[^0-9]+$", "ab1c"), 0.0f);
  EXPECT_EQ(sl::sl_match("^[[:digit:]]{3}-[[:alpha:]]{2,}$", "123-ab"), 1.0f);
  EXPECT_EQ(sl::sl_match("^[[:digit:]]{3}-[[:alpha:]]{2,}$", "12-ab"), 0.0f);
  EXPECT_EQ(sl::sl_match("^x{2,3}$", "xxxx"), 0.0f);
  EXPECT_EQ(sl::sl_match("^x{2,3}$", "xxx"), 1.0f);
  EXPECT_EQ(sl::sl_match("^x{2}$", "xx"), 1.0f);
  EXPECT_EQ(sl::sl_match("a.c", "abc"), 1.0f);
  EXPECT_EQ(sl::sl_match("a\\.c", "abc"), 0.0f);
  EXPECT_EQ(sl::sl_match("a\\.c", "a.c"), 1.0f);
  EXPECT_EQ(sl::sl_match("[]a]", "]"), 1.0f);
  EXPECT_EQ(sl::sl_match("a{x", "a{x"), 1.0f);  // not a bound: literal
}

TEST(SlanderLibMatch, BadPatternsAreReportedAndGiveZero) {
  std::vector<std::string> faults;
  sl::FaultSink sink = [&](std::string_view m) { faults.emplace_back(m); };
  EXPECT_EQ(sl::sl_match("(abc", "abc", sink), 0.0f);
  EXPECT_EQ(sl::sl_match("abc)", "abc", sink), 0.0f);
  EXPECT_EQ(sl::sl_match("[abc", "abc", sink), 0.0f);
  EXPECT_EQ(sl::sl_match("[[:nope:]]", "abc", sink), 0.0f);
  EXPECT_EQ(sl::sl_match("a{3,1}", "aaa", sink), 0.0f);
  EXPECT_EQ(sl::sl_match("a{1000}", "aaa", sink), 0.0f);
  EXPECT_EQ(sl::sl_match("x\\", "x", sink), 0.0f);
  EXPECT_EQ(sl::sl_match(std::string(300, '('), "x", sink), 0.0f);
  EXPECT_EQ(faults.size(), 8u);
  std::string error;
  EXPECT_FALSE(sl::Regex::compile("(a", &error).has_value());
  EXPECT_NE(error.find("missing ')'"), std::string::npos);
}

TEST(SlanderLibMatch, HostilePatternsFinishQuickly) {
  // Exponential for a backtracking matcher; linear here.
  const std::string subject(5000, 'a');
  EXPECT_EQ(sl::sl_match("^(a*)*b$", subject), 0.0f);
  EXPECT_EQ(sl::sl_match("(a|aa)+c", subject), 0.0f);
  EXPECT_EQ(sl::sl_match("((a{1,10}){1,10}){1,2}b", std::string(200, 'a')), 0.0f);
  // Empty loops terminate.
  EXPECT_EQ(sl::sl_match("^(a*|b*)*$", "abba"), 1.0f);
  EXPECT_EQ(sl::sl_match("()*x", "x"), 1.0f);
  // A long subject does not recurse.
  EXPECT_EQ(sl::sl_match("needle", std::string(1000000, 'h') + "needle"), 1.0f);
  // Program size is bounded.
  std::string error;
  EXPECT_FALSE(sl::Regex::compile("((((a{255}){255}){255}){255})", &error).has_value());
  EXPECT_NE(error.find("instructions"), std::string::npos);
}

TEST(SlanderLibMatch, CompiledRegexIsReusable) {
  const auto re = sl::Regex::compile("^shadow_[0-9]+\\.tx$");
  ASSERT_TRUE(re.has_value());
  EXPECT_TRUE(re->search("shadow_12.tx"));
  EXPECT_FALSE(re->search("shadow_.tx"));
  sl::Regex copy = *re;
  EXPECT_TRUE(copy.search("shadow_0.tx"));
}

TEST(SlanderLibMatch, RandomPatternsNeverCrash) {
  // Patterns assembled from regex metacharacters: each either compiles or reports an error, and
  // every compiled one searches a subject without trouble.
  const char alphabet[] = "ab()[]{}|*+?^$.\\-,0123:^";
  std::uint32_t state = 7;
  int compiled = 0;
  for (int k = 0; k < 3000; ++k) {
    std::string pattern;
    state = state * 1664525U + 1013904223U;
    const int len = 1 + static_cast<int>((state >> 16) % 24);
    for (int c = 0; c < len; ++c) {
      state = state * 1664525U + 1013904223U;
      pattern += alphabet[(state >> 16) % (sizeof alphabet - 1)];
    }
    std::string error;
    const auto re = sl::Regex::compile(pattern, &error);
    if (re) {
      ++compiled;
      (void)re->search("aab(b)ab{2}a$b^a");
    } else {
      EXPECT_FALSE(error.empty()) << pattern;
    }
  }
  EXPECT_GT(compiled, 100);
}
