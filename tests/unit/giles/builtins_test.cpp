// Every row of slander/builtins.def type-checks when called with its own argument types (and is
// the row chosen), and a call with a wrong argument type is rejected.
#include <gtest/gtest.h>

#include <set>

#include "test_util.h"

namespace {

struct Row {
  std::string name, ret, args;
};

std::vector<Row> rows() {
  std::vector<Row> r;
#define BUILTIN(name, ret, args, flags) r.push_back({#name, ret, args});
#include "slander/builtins.def"
#undef BUILTIN
  return r;
}

std::string mangle(const Row& r) {
  std::string id = r.name + "_" + r.ret;
  for (char c : r.args) {
    switch (c) {
      case '[': id += 'A'; break;
      case '?': id += 'O'; break;
      case '+': id += 'R'; break;
      case '*': id += 'V'; break;
      case '.': id += 'E'; break;
      default: id += c;
    }
  }
  return id;
}

struct Arg {
  char code;
  bool array = false, output = false;
};

std::vector<Arg> decode(const std::string& args, bool& tv, bool& rep, bool& ell) {
  std::vector<Arg> out;
  Arg cur{};
  tv = rep = ell = false;
  for (char c : args) {
    if (c == '[') cur.array = true;
    else if (c == '?') cur.output = true;
    else if (c == '*') tv = true;
    else if (c == '+') rep = true;
    else if (c == '.') ell = true;
    else {
      cur.code = c;
      out.push_back(cur);
      cur = Arg{};
    }
  }
  return out;
}

// A variable of each type, declared in the test shader: f0 c0 p0 v0 n0 m0 s0, arrays af0 ...
std::string var_for(const Arg& a, int i) {
  char c = a.code == 'a' ? 'f' : a.code;
  return std::string(a.array ? "a" : "") + c + std::to_string(i);
}

std::string decls() {
  std::string d;
  const char* types[] = {"float f", "color c", "point p", "vector v", "normal n", "matrix m", "string s"};
  for (int i = 0; i < 12; ++i)
    for (const char* t : types) {
      std::string tn(t);
      std::string base = tn.substr(0, tn.find(' '));
      char code = tn.back();
      d += "    " + base + " " + code + std::to_string(i) + ";\n";
      d += "    " + base + " a" + code + std::to_string(i) + "[4];\n";
    }
  return d;
}

std::string ret_type(char c) {
  switch (c) {
    case 'f': return "float";
    case 'c': return "color";
    case 'p': return "point";
    case 'v': return "vector";
    case 'n': return "normal";
    case 'm': return "matrix";
    case 's': return "string";
    default: return "";
  }
}

std::string shader_with(const std::string& stmt) {
  return "surface t()\n{\n" + decls() + "    illuminance(P) {\n        " + stmt + "\n    }\n}\n";
}

std::string call_text(const Row& r, const std::vector<std::string>& args) {
  std::string call = r.name + "(";
  for (size_t i = 0; i < args.size(); ++i) call += (i ? ", " : "") + args[i];
  call += ")";
  if (r.ret == "x") return call + ";";
  return ret_type(r.ret[0]) + " result = " + call + ";";
}

TEST(GilesBuiltins, EveryRowTypeChecksAndIsChosen) {
  int checked = 0;
  for (const Row& r : rows()) {
    bool tv, rep, ell;
    std::vector<Arg> a = decode(r.args, tv, rep, ell);
    std::vector<std::string> args;
    for (size_t i = 0; i < a.size(); ++i) args.push_back(var_for(a[i], static_cast<int>(i)));
    if (tv) {
      args.push_back("\"blur\"");
      args.push_back("f7");
    }
    if (ell) args.push_back("f7");
    giles::Result res = giles_test::compile(shader_with(call_text(r, args)));
    std::string id = mangle(r);
    ASSERT_TRUE(res.ok) << id << "\n" << res.diagnostics_text();
    EXPECT_NE(res.slc.find("call " + id + " "), std::string::npos) << id << " was not chosen:\n" << res.slc;
    ++checked;
  }
  EXPECT_GT(checked, 200);
}

TEST(GilesBuiltins, WrongArgumentTypesAreRejected) {
  std::vector<Row> all = rows();
  int rejected = 0;
  for (const Row& r : all) {
    bool tv, rep, ell;
    std::vector<Arg> a = decode(r.args, tv, rep, ell);
    std::vector<std::string> args;
    for (size_t i = 0; i < a.size(); ++i) args.push_back(var_for(a[i], static_cast<int>(i)));
    if (a.empty()) {
      args.push_back("m7");  // one argument too many, of a type no zero-argument row takes
    } else {
      // Replace the first argument by a type that converts to nothing it could be.
      bool str = a[0].code == 's' || a[0].code == 'a';
      args[0] = str ? "c7" : (a[0].array ? "f7" : "s7");
      if (a[0].code == 'a' && a[0].array) args[0] = "f7";
    }
    // Skip if some row of the same name legitimately accepts the replacement in position 0.
    bool other_accepts = false;
    for (const Row& o : all) {
      if (o.name != r.name) continue;
      bool t2, r2, e2;
      std::vector<Arg> oa = decode(o.args, t2, r2, e2);
      if (oa.empty()) continue;
      char want = args[0][0] == 's' ? 's' : args[0][0] == 'c' ? 'c' : args[0][0] == 'f' ? 'f' : 'm';
      if ((oa[0].code == want || oa[0].code == 'a') && !oa[0].array) other_accepts = true;
      if (want == 'f' && (oa[0].code == 'c' || oa[0].code == 'p' || oa[0].code == 'v' || oa[0].code == 'n') &&
          !oa[0].array && !oa[0].output)
        other_accepts = true;
    }
    if (other_accepts) continue;
    giles::Result res = giles_test::compile(shader_with(call_text(r, args)));
    EXPECT_FALSE(res.ok) << mangle(r) << " accepted " << args[0];
    if (!res.ok) {
      EXPECT_NE(res.diagnostics_text().find("no built-in '" + r.name + "' takes"), std::string::npos)
          << res.diagnostics_text();
      ++rejected;
    }
  }
  EXPECT_GT(rejected, 150);
}

TEST(GilesBuiltins, ReturnTypeSelectsTheOverload) {
  giles::Result r = giles_test::compile_body(
      "color c = noise(P); float f = noise(P); vector v = noise(P, 1); float g = float noise(s, t);\n"
      "point q = cellnoise(P); color k = color random();\nCi = c + f + g + color(v) + color(q) + k;");
  ASSERT_TRUE(r.ok) << r.diagnostics_text();
  for (const char* id : {"noise_cp ", "noise_fp ", "noise_vpf ", "noise_fff ", "cellnoise_pp ", "random_c "})
    EXPECT_NE(r.slc.find(std::string("call ") + id), std::string::npos) << id;
}

TEST(GilesBuiltins, PointVectorNormalConvert) {
  giles::Result r = giles_test::compile_body(
      "normal Nn = normalize(N); float l = length(P); vector R = reflect(I, Nn);\n"
      "point T = transform(\"world\", N); Ci = color(l) + color(xcomp(R)) + color(ycomp(T));");
  ASSERT_TRUE(r.ok) << r.diagnostics_text();
}

TEST(GilesBuiltins, TokenValueListsNeedNamePairs) {
  EXPECT_TRUE(giles_test::compile_body("float x = texture(\"a.tx\", s, t, \"blur\", 0.1, \"width\", 2); Ci = x;").ok);
  giles::Result r = giles_test::compile_body("float x = texture(\"a.tx\", s, t, \"blur\"); Ci = x;");
  EXPECT_FALSE(r.ok);
  r = giles_test::compile_body("float x = texture(\"a.tx\", s, t, 0.1, 2); Ci = x;");
  EXPECT_FALSE(r.ok);
}

TEST(GilesBuiltins, TextureChannelBecomesATokenValuePair) {
  giles::Result r = giles_test::compile_body("float a = texture(\"map.tx\"[2], s, t); Ci = a;");
  ASSERT_TRUE(r.ok) << r.diagnostics_text();
  EXPECT_TRUE(giles_test::has_line(r.slc, "const uniform string $c1 \"channel\"") ||
              r.slc.find("\"channel\"") != std::string::npos);
  EXPECT_NE(r.slc.find("call texture_fsffV a $c0 s t $c2 $c1"), std::string::npos) << r.slc;
}

TEST(GilesBuiltins, LightsourceOnlyInsideIlluminance) {
  giles::Result r = giles_test::compile_body("float x = 0; lightsource(\"__nonspecular\", x); Ci = x;");
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.diagnostics_text().find("only allowed inside an illuminance loop"), std::string::npos);
}

TEST(GilesBuiltins, MangledIdsAreUnique) {
  std::set<std::string> seen;
  for (const Row& r : rows()) EXPECT_TRUE(seen.insert(mangle(r)).second) << mangle(r);
}

}  // namespace
