// gui_check: checks what a scripted viewer run left behind.
//   gui_check --state STATE.json --expect EXPECT.txt    every expectation holds in the JSON
//   gui_check --nonblank SHOT.png [W H]                  the screenshot is not one flat colour
// Expectation lines: JSON-POINTER OP VALUE, OP one of == != < <= > >= (VALUE a JSON literal)
// or `contains` (VALUE a string: in the string, or in one string of the array), or
// `JSON-POINTER exists`. `#` starts a comment. Every failure is printed; exit 1 if any.
#include <OpenImageIO/imageio.h>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

int check_state(const std::string& state_path, const std::string& expect_path) {
  std::ifstream state_in(state_path);
  if (!state_in) {
    fmt::print(stderr, "gui_check: no state file {}\n", state_path);
    return 1;
  }
  nlohmann::json state;
  try {
    state = nlohmann::json::parse(state_in);
  } catch (const std::exception& e) {
    fmt::print(stderr, "gui_check: {} is not JSON: {}\n", state_path, e.what());
    return 1;
  }
  std::ifstream expect_in(expect_path);
  if (!expect_in) {
    fmt::print(stderr, "gui_check: no expectation file {}\n", expect_path);
    return 1;
  }
  int failures = 0, line_number = 0;
  std::string line;
  while (std::getline(expect_in, line)) {
    ++line_number;
    if (auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream words(line);
    std::string pointer, op;
    if (!(words >> pointer)) continue;
    words >> op;
    std::string rest;
    std::getline(words, rest);
    auto fail = [&](const std::string& why) {
      fmt::print(stderr, "{}:{}: expectation failed: {} ({})\n", expect_path, line_number, line, why);
      ++failures;
    };
    nlohmann::json actual;
    try {
      actual = state.at(nlohmann::json::json_pointer(pointer));
    } catch (const std::exception&) {
      fail("no such field in " + state_path);
      continue;
    }
    if (op == "exists") continue;
    nlohmann::json expected;
    try {
      expected = nlohmann::json::parse(rest);
    } catch (const std::exception&) {
      fail("bad expected value");
      continue;
    }
    bool ok = false;
    if (op == "==") ok = actual == expected;
    else if (op == "!=") ok = actual != expected;
    else if (op == "contains") {
      // A string that holds VALUE (a string), or an array with such a string.
      if (!expected.is_string()) {
        fail("contains needs a string");
        continue;
      }
      const std::string part = expected.get<std::string>();
      auto holds = [&](const nlohmann::json& v) { return v.is_string() && v.get<std::string>().find(part) != std::string::npos; };
      if (actual.is_array()) ok = std::any_of(actual.begin(), actual.end(), holds);
      else ok = holds(actual);
    } else if (actual.is_number() && expected.is_number()) {
      const double a = actual.get<double>(), e = expected.get<double>();
      if (op == "<") ok = a < e;
      else if (op == "<=") ok = a <= e;
      else if (op == ">") ok = a > e;
      else if (op == ">=") ok = a >= e;
      else {
        fail("unknown operator " + op);
        continue;
      }
    } else {
      fail("operator " + op + " needs numbers");
      continue;
    }
    if (!ok) fail("actual value " + actual.dump());
  }
  return failures ? 1 : 0;
}

int check_nonblank(const std::string& path, int want_w, int want_h) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) {
    fmt::print(stderr, "gui_check: cannot open screenshot {}\n", path);
    return 1;
  }
  const OIIO::ImageSpec& spec = in->spec();
  std::vector<float> pixels(std::size_t(spec.width) * spec.height * spec.nchannels);
  in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels.data());
  in->close();
  if (want_w > 0 && (spec.width != want_w || spec.height != want_h)) {
    fmt::print(stderr, "gui_check: {} is {}x{}, expected {}x{}\n", path, spec.width, spec.height, want_w, want_h);
    return 1;
  }
  double sum = 0, sum2 = 0;
  std::size_t n = 0, distinct_rows = 0;
  for (int y = 0; y < spec.height; ++y) {
    bool row_varies = false;
    for (int x = 0; x < spec.width; ++x)
      for (int c = 0; c < std::min(3, spec.nchannels); ++c) {
        const float v = pixels[(std::size_t(y) * spec.width + x) * spec.nchannels + c];
        sum += v, sum2 += double(v) * v, ++n;
        if (std::fabs(v - pixels[std::size_t(y) * spec.width * spec.nchannels + c]) > 0.02f) row_varies = true;
      }
    distinct_rows += row_varies;
  }
  const double mean = sum / double(n), stddev = std::sqrt(std::max(0.0, sum2 / double(n) - mean * mean));
  if (stddev < 0.02 || distinct_rows < std::size_t(spec.height) / 10) {
    fmt::print(stderr, "gui_check: {} looks blank (stddev {:.4f}, {} varying rows)\n", path, stddev, distinct_rows);
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.size() == 4 && args[0] == "--state" && args[2] == "--expect") return check_state(args[1], args[3]);
  if ((args.size() == 2 || args.size() == 4) && args[0] == "--nonblank")
    return check_nonblank(args[1], args.size() == 4 ? std::stoi(args[2]) : 0, args.size() == 4 ? std::stoi(args[3]) : 0);
  fmt::print(stderr, "usage: gui_check --state STATE.json --expect EXPECT.txt | --nonblank SHOT.png [W H]\n");
  return 2;
}
