// Script parsing (see script.h): split each line into words, look the first up in a table of
// command names with their argument shapes, convert numbers strictly.
#include "viewer/script.h"

#include <charconv>
#include <cstdlib>
#include <fmt/format.h>

namespace buffy::viewer {

namespace {

struct Word {
  std::string text;
  int column;  // 1-based
};

std::vector<Word> split_words(std::string_view line) {
  std::vector<Word> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    if (i >= line.size() || line[i] == '#') break;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    words.push_back({std::string(line.substr(start, i - start)), int(start) + 1});
  }
  return words;
}

bool parse_int(const std::string& s, int& out) {
  auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && end == s.data() + s.size();
}

bool parse_float(const std::string& s, float& out) {
  char* end = nullptr;
  out = std::strtof(s.c_str(), &end);
  return !s.empty() && end == s.c_str() + s.size();
}

struct OpInfo {
  const char* name;
  ScriptOp op;
};

constexpr OpInfo kOps[] = {
    {"render", ScriptOp::Render},     {"pick", ScriptOp::Pick},       {"break", ScriptOp::Break},
    {"delete", ScriptOp::Delete},     {"run", ScriptOp::Run},         {"continue", ScriptOp::Continue},
    {"step", ScriptOp::Step},         {"next", ScriptOp::Next},       {"finish", ScriptOp::Finish},
    {"stepi", ScriptOp::Stepi},       {"until", ScriptOp::Until},     {"reset", ScriptOp::Reset},
    {"inspect", ScriptOp::Inspect},   {"overlay", ScriptOp::Overlay}, {"edit", ScriptOp::Edit},
    {"screenshot", ScriptOp::Screenshot}, {"save", ScriptOp::Save},   {"state", ScriptOp::State},
    {"quit", ScriptOp::Quit},         {"watch", ScriptOp::Watch},
    {"nan", ScriptOp::Nan},           {"back", ScriptOp::Back},       {"forward", ScriptOp::Forward},
    {"filmstrip", ScriptOp::Filmstrip},
    {"alias", ScriptOp::Alias},       {"spectrum", ScriptOp::Spectrum}, {"range", ScriptOp::Range},
};

}  // namespace

const char* script_op_name(ScriptOp op) {
  for (const OpInfo& info : kOps)
    if (info.op == op) return info.name;
  return "?";
}

std::optional<std::vector<ScriptCommand>> parse_script(std::string_view text,
                                                       const std::string& filename,
                                                       std::string& error) {
  std::vector<ScriptCommand> commands;
  int line_number = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = text.substr(pos, end - pos);
    ++line_number;
    pos = end + 1;
    const std::vector<Word> words = split_words(line);
    if (words.empty()) {
      if (end == text.size()) break;
      continue;
    }
    auto fail = [&](const Word& at, const std::string& message) {
      std::string shown(line);
      if (!shown.empty() && shown.back() == '\r') shown.pop_back();
      error = fmt::format("{}:{}:{}: error: {}\n{}\n{}^", filename, line_number, at.column, message,
                          shown, std::string(std::size_t(at.column - 1), ' '));
      return std::nullopt;
    };
    const OpInfo* info = nullptr;
    for (const OpInfo& candidate : kOps)
      if (words[0].text == candidate.name) info = &candidate;
    if (!info) return fail(words[0], fmt::format("unknown command '{}'", words[0].text));
    ScriptCommand cmd;
    cmd.op = info->op;
    cmd.line = line_number;
    cmd.text = std::string(line.substr(words[0].column - 1));
    const std::size_t nargs = words.size() - 1;
    auto expect = [&](std::size_t n, const char* usage) -> bool {
      if (nargs == n) return true;
      fail(nargs > n ? words[n + 1] : words.back(), fmt::format("usage: {}", usage));
      return false;
    };
    auto int_arg = [&](std::size_t i, int& out) -> bool {
      if (parse_int(words[i].text, out)) return true;
      fail(words[i], fmt::format("expected an integer, found '{}'", words[i].text));
      return false;
    };
    switch (cmd.op) {
      case ScriptOp::Pick:
        if (!expect(2, "pick X Y") || !int_arg(1, cmd.x) || !int_arg(2, cmd.y)) return std::nullopt;
        break;
      case ScriptOp::Break:
        if (nargs < 1) return fail(words[0], "usage: break [FILE:]LINE [if EXPR]");
        // FILE:LINE: a breakpoint in another shader's source (a light's, the displacement's).
        if (const std::size_t colon = words[1].text.rfind(':'); colon != std::string::npos && colon > 0) {
          cmd.path = words[1].text.substr(0, colon);
          if (!parse_int(words[1].text.substr(colon + 1), cmd.target_line))
            return fail(words[1], fmt::format("expected FILE:LINE, found '{}'", words[1].text));
        } else if (!int_arg(1, cmd.target_line)) {
          return std::nullopt;
        }
        if (nargs > 1) {
          if (words[2].text != "if" || nargs < 3)
            return fail(words[2], "usage: break LINE [if EXPR]");
          cmd.name = std::string(line.substr(words[3].column - 1));
          while (!cmd.name.empty() && (cmd.name.back() == '\r' || cmd.name.back() == ' '))
            cmd.name.pop_back();
        }
        break;
      case ScriptOp::Delete:
      case ScriptOp::Until:
        if (!expect(1, cmd.op == ScriptOp::Delete ? "delete LINE" : "until LINE") ||
            !int_arg(1, cmd.target_line))
          return std::nullopt;
        break;
      case ScriptOp::Inspect:
        if (nargs != 1 && nargs != 3) return fail(words.back(), "usage: inspect VAR [LO HI] | inspect VAR --at LINE");
        cmd.name = words[1].text;
        if (nargs == 3 && words[2].text == "--at") {
          if (!int_arg(3, cmd.target_line)) return std::nullopt;
        } else if (nargs == 3) {
          cmd.fixed_range = true;
          if (!parse_float(words[2].text, cmd.lo)) return fail(words[2], "expected a number");
          if (!parse_float(words[3].text, cmd.hi)) return fail(words[3], "expected a number");
        }
        break;
      case ScriptOp::Watch:
        if (nargs < 1) return fail(words[0], "usage: watch EXPR");
        cmd.name = std::string(line.substr(words[1].column - 1));
        while (!cmd.name.empty() && (cmd.name.back() == '\r' || cmd.name.back() == ' ')) cmd.name.pop_back();
        break;
      case ScriptOp::Alias:
        if (nargs < 1) return fail(words[0], "usage: alias EXPR");
        cmd.name = std::string(line.substr(words[1].column - 1));
        while (!cmd.name.empty() && (cmd.name.back() == '\r' || cmd.name.back() == ' ')) cmd.name.pop_back();
        break;
      case ScriptOp::Range:
        if (nargs != 1 && nargs != 3) return fail(nargs ? words.back() : words[0], "usage: range VAR [LO HI]");
        cmd.name = words[1].text;
        if (nargs == 3) {
          cmd.fixed_range = true;
          if (!parse_float(words[2].text, cmd.lo)) return fail(words[2], "expected a number");
          if (!parse_float(words[3].text, cmd.hi)) return fail(words[3], "expected a number");
          if (!(cmd.lo <= cmd.hi)) return fail(words[2], "LO must not exceed HI");
        }
        break;
      case ScriptOp::Spectrum:
        if (!expect(1, "spectrum PATH")) return std::nullopt;
        cmd.path = words[1].text;
        break;
      case ScriptOp::Overlay:
        if (nargs < 1) return fail(words[0], "usage: overlay VAR");
        cmd.name = std::string(line.substr(words[1].column - 1));
        while (!cmd.name.empty() && (cmd.name.back() == '\r' || cmd.name.back() == ' ')) cmd.name.pop_back();
        break;
      case ScriptOp::Edit:
      case ScriptOp::Screenshot:
      case ScriptOp::State:
        if (!expect(1, fmt::format("{} PATH", info->name).c_str())) return std::nullopt;
        cmd.path = words[1].text;
        break;
      case ScriptOp::Filmstrip:
        if (!expect(3, "filmstrip VAR LINE PATH") || !int_arg(2, cmd.target_line)) return std::nullopt;
        cmd.name = words[1].text;
        cmd.path = words[3].text;
        break;
      case ScriptOp::Save:
        if (!expect(2, "save VAR PATH")) return std::nullopt;
        cmd.name = words[1].text;
        cmd.path = words[2].text;
        break;
      default:
        if (!expect(0, info->name)) return std::nullopt;
        break;
    }
    commands.push_back(std::move(cmd));
    if (end == text.size()) break;
  }
  return commands;
}

}  // namespace buffy::viewer
