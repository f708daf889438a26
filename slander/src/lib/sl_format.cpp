// printf/format engine: walks the pattern once, and for each conversion rebuilds a C format
// spec (flags, width, precision) that snprintf applies to one number at a time; triples and
// matrices apply it per component. Width and precision are capped so hostile patterns cannot
// allocate without bound.
#include "sl_format.h"

#include <cmath>
#include <cstdio>
#include <limits>

namespace slander::lib {
namespace {

constexpr int kMaxWidth = 1024;  // width and precision above this are clamped (and reported)

struct Spec {
  std::string flags;
  int width = -1;
  int precision = -1;
  char conv = 0;
};

std::string c_spec(const Spec& s, const char* length, char conv) {
  std::string f = "%" + s.flags;
  if (s.width >= 0) f += std::to_string(s.width);
  if (s.precision >= 0) f += "." + std::to_string(s.precision);
  f += length;
  f += conv;
  return f;
}

template <typename T>
void append_printf(std::string& out, const std::string& fmt, T value) {
  char buf[256];
  // The format strings are built only from validated flags/width/precision and a known
  // conversion, so the non-literal format is safe here.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wformat-nonliteral"
  const int len = std::snprintf(buf, sizeof buf, fmt.c_str(), value);
  if (len < 0) return;
  if (static_cast<size_t>(len) < sizeof buf) {
    out.append(buf, static_cast<size_t>(len));
    return;
  }
  std::string big(static_cast<size_t>(len) + 1, '\0');
  std::snprintf(big.data(), big.size(), fmt.c_str(), value);
#pragma GCC diagnostic pop
  big.resize(static_cast<size_t>(len));
  out += big;
}

long long to_integer(float v) {
  if (!std::isfinite(v)) return 0;
  const double d = std::trunc(static_cast<double>(v));
  if (d >= 9.2e18) return std::numeric_limits<long long>::max();
  if (d <= -9.2e18) return std::numeric_limits<long long>::min();
  return static_cast<long long>(d);
}

void append_float(std::string& out, const Spec& s, char conv, float v) {
  switch (conv) {
    case 'd':
    case 'i': append_printf(out, c_spec(s, "ll", 'd'), to_integer(v)); break;
    case 'x':
    case 'X':
    case 'o':
      append_printf(out, c_spec(s, "ll", conv), static_cast<unsigned long long>(to_integer(v)));
      break;
    default: append_printf(out, c_spec(s, "", conv), static_cast<double>(v)); break;
  }
}

void append_components(std::string& out, const Spec& s, char conv, const float* v, int count) {
  for (int k = 0; k < count; ++k) {
    if (k) out += ' ';
    append_float(out, s, conv, v[k]);
  }
}

void append_string(std::string& out, const Spec& s, std::string_view str) {
  size_t len = str.size();
  if (s.precision >= 0 && static_cast<size_t>(s.precision) < len)
    len = static_cast<size_t>(s.precision);
  const size_t width = s.width > 0 ? static_cast<size_t>(s.width) : 0;
  const bool left = s.flags.find('-') != std::string::npos;
  const size_t pad = width > len ? width - len : 0;
  if (!left) out.append(pad, ' ');
  out.append(str.substr(0, len));
  if (left) out.append(pad, ' ');
}

// Print a value with a conversion of the numeric family ('f','e','g','d',...).
void append_numeric(std::string& out, const Spec& s, char conv, const FormatValue& v) {
  switch (v.type) {
    case FormatValue::Type::Float: append_float(out, s, conv, v.f); break;
    case FormatValue::Type::Triple: {
      const float c[3] = {v.v.x, v.v.y, v.v.z};
      append_components(out, s, conv, c, 3);
      break;
    }
    case FormatValue::Type::Matrix: append_components(out, s, conv, &v.m[0][0], 16); break;
    case FormatValue::Type::String: append_string(out, s, v.s); break;
  }
}

const char* type_name(FormatValue::Type t) {
  switch (t) {
    case FormatValue::Type::Float: return "float";
    case FormatValue::Type::Triple: return "triple";
    case FormatValue::Type::Matrix: return "matrix";
    case FormatValue::Type::String: return "string";
  }
  return "value";
}

}  // namespace

std::string sl_format(std::string_view pattern, std::span<const FormatValue> args,
                      const FaultSink& fault) {
  std::string out;
  size_t next = 0;  // next argument
  auto take = [&]() -> const FormatValue* { return next < args.size() ? &args[next++] : nullptr; };
  auto report = [&](const std::string& m) {
    if (fault) fault("format: " + m);
  };
  bool reported_cap = false;
  for (size_t i = 0; i < pattern.size(); ++i) {
    const char ch = pattern[i];
    if (ch != '%') {
      out += ch;
      continue;
    }
    const size_t start = i;
    ++i;
    if (i >= pattern.size()) {
      report("the pattern ends with a lone '%'");
      out += '%';
      break;
    }
    if (pattern[i] == '%') {
      out += '%';
      continue;
    }
    Spec s;
    while (i < pattern.size() && std::string_view("-+ 0#").find(pattern[i]) != std::string_view::npos) {
      if (s.flags.size() < 8) s.flags += pattern[i];
      ++i;
    }
    auto read_count = [&](int* value) {
      if (i < pattern.size() && pattern[i] == '*') {
        ++i;
        const FormatValue* a = take();
        if (!a || a->type != FormatValue::Type::Float) {
          report("'*' needs a float argument");
          *value = 0;
          return;
        }
        const long long v = to_integer(a->f);
        if (v < 0) {
          if (value == &s.width) s.flags += '-';
          *value = static_cast<int>(v < -kMaxWidth ? kMaxWidth : -v);
          if (value == &s.precision) *value = -1;
        } else {
          *value = static_cast<int>(v > kMaxWidth ? kMaxWidth : v);
        }
        return;
      }
      long long v = -1;
      while (i < pattern.size() && pattern[i] >= '0' && pattern[i] <= '9') {
        v = (v < 0 ? 0 : v) * 10 + (pattern[i] - '0');
        if (v > 1000000) v = 1000000;
        ++i;
      }
      *value = static_cast<int>(v);
    };
    read_count(&s.width);
    if (i < pattern.size() && pattern[i] == '.') {
      ++i;
      read_count(&s.precision);
      if (s.precision < 0) s.precision = 0;
    }
    if (s.width > kMaxWidth || s.precision > kMaxWidth) {
      if (!reported_cap) report("width or precision above " + std::to_string(kMaxWidth) + " is clamped");
      reported_cap = true;
      if (s.width > kMaxWidth) s.width = kMaxWidth;
      if (s.precision > kMaxWidth) s.precision = kMaxWidth;
    }
    while (i < pattern.size() && (pattern[i] == 'l' || pattern[i] == 'h')) ++i;  // C habits
    if (i >= pattern.size()) {
      report("the pattern ends inside a conversion");
      out.append(pattern.substr(start));
      break;
    }
    const char conv = pattern[i];
    if (std::string_view("fFeEgGdixXosSpcm").find(conv) == std::string_view::npos) {
      report(std::string("unknown conversion '%") + conv + "' is copied as written");
      out.append(pattern.substr(start, i - start + 1));
      continue;
    }
    const FormatValue* a = take();
    if (!a) {
      report(std::string("too few arguments for '%") + conv + "'");
      out += "<missing>";
      continue;
    }
    switch (conv) {
      case 's':
      case 'S':
        if (a->type == FormatValue::Type::String) {
          append_string(out, s, a->s);
        } else {
          Spec g = s;
          append_numeric(out, g, 'g', *a);
        }
        break;
      case 'p':
      case 'c':
      case 'm': {
        if (a->type == FormatValue::Type::String) {
          report(std::string("'%") + conv + "' given a string");
          append_string(out, s, a->s);
          break;
        }
        if ((conv == 'm') != (a->type == FormatValue::Type::Matrix) &&
            a->type != FormatValue::Type::Float)
          report(std::string("'%") + conv + "' given a " + type_name(a->type));
        if (a->type == FormatValue::Type::Float) {
          // A float promotes: to a triple (x, x, x) or to the matrix x·identity.
          const float x = a->f;
          const FormatValue promoted =
              conv == 'm' ? FormatValue::of_matrix(Imath::M44f(x, 0, 0, 0, 0, x, 0, 0, 0, 0, x, 0,
                                                               0, 0, 0, x))
                          : FormatValue::of_triple(Imath::V3f(x));
          append_numeric(out, s, 'f', promoted);
        } else {
          append_numeric(out, s, 'f', *a);
        }
        break;
      }
      default:
        if (a->type == FormatValue::Type::String)
          report(std::string("'%") + conv + "' given a string");
        append_numeric(out, s, conv == 'F' ? 'f' : conv, *a);
        break;
    }
  }
  if (next < args.size())
    report(std::to_string(args.size() - next) + " argument(s) left over after the pattern");
  return out;
}

std::string sl_concat(std::span<const std::string_view> parts) {
  size_t total = 0;
  for (std::string_view p : parts) total += p.size();
  std::string out;
  out.reserve(total);
  for (std::string_view p : parts) out.append(p);
  return out;
}

}  // namespace slander::lib
