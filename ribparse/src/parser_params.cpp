// Argument readers and parameter lists. Fixed arguments accept a value or a one-element array
// (as real RIB writers produce); arrays accept ASCII `[ ... ]` or binary 0310 float arrays.
// Parameter tokens are typed through inline declarations, the Declare dictionary (which starts
// with the standard tokens) or, for shader and option-like requests only, inferred from the
// values. Value counts are then checked against the request's class counts.
#include <cmath>
#include <cstring>
#include <limits>

#include "parser_impl.h"

namespace ribparse {

using namespace detail;

namespace {

float decode_be_float(const unsigned char* p) {
  uint32_t u = (uint32_t(p[0]) << 24) | (uint32_t(p[1]) << 16) | (uint32_t(p[2]) << 8) | p[3];
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}

std::string fmt_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

}  // namespace

bool Parser::Impl::at_request_end() {
  Token& t = lex->peek();
  return t.kind == TokKind::Request || t.kind == TokKind::End;
}

bool Parser::Impl::expect_no_args() {
  if (at_request_end()) return true;
  Token& t = lex->next();
  if (t.kind == TokKind::Error) error_at(t, t.message, t.code);
  else error_at(t, req_name() + ": unexpected " + describe_token(t) + " (takes no more arguments)");
  return false;
}

bool Parser::Impl::read_number(double* v, bool* is_int, const char* what) {
  Token& t = lex->peek();
  if (t.kind == TokKind::Request || t.kind == TokKind::End) {
    error_req(std::string("missing ") + what, ErrorCode::MissingData);
    return false;
  }
  if (t.kind == TokKind::FloatArray) {
    Token& a = lex->next();
    if (a.count != 1) {
      error_at(a, req_name() + ": expected one number for " + what + ", found an array of " +
                      std::to_string(a.count));
      return false;
    }
    *v = decode_be_float(a.raw);
    *is_int = false;
    if (!std::isfinite(*v)) {
      error_at(a, req_name() + ": " + what + " is not a finite number", ErrorCode::Range);
      return false;
    }
    return true;
  }
  bool bracket = false;
  if (t.kind == TokKind::ArrayBegin) {
    lex->next();
    bracket = true;
  }
  Token& x = lex->next();
  if (x.kind == TokKind::Int) {
    *v = double(x.ival);
    *is_int = true;
  } else if (x.kind == TokKind::Float) {
    *v = x.fval;
    *is_int = false;
  } else {
    if (x.kind == TokKind::Error) error_at(x, x.message, x.code);
    else error_at(x, req_name() + ": expected a number for " + what + ", found " + describe_token(x),
                  ErrorCode::Syntax);
    return false;
  }
  if (bracket) {
    Token& c = lex->next();
    if (c.kind != TokKind::ArrayEnd) {
      error_at(c, req_name() + ": expected one number for " + what + " (missing ']')");
      return false;
    }
  }
  return true;
}

bool Parser::Impl::arg_float(float* out, const char* what) {
  double v;
  bool is_int;
  if (!read_number(&v, &is_int, what)) return false;
  if (std::fabs(v) > double(std::numeric_limits<float>::max())) {
    error_req(std::string(what) + " is out of range", ErrorCode::Range);
    return false;
  }
  *out = float(v);
  return true;
}

bool Parser::Impl::arg_int(int* out, const char* what) {
  double v;
  bool is_int;
  if (!read_number(&v, &is_int, what)) return false;
  if (v != std::floor(v)) {
    error_req(std::string("expected an integer for ") + what + ", found " + fmt_number(v),
              ErrorCode::Syntax);
    return false;
  }
  if (v < double(std::numeric_limits<int>::min()) || v > double(std::numeric_limits<int>::max())) {
    error_req(std::string(what) + " " + fmt_number(v) + " is out of range", ErrorCode::Range);
    return false;
  }
  *out = int(v);
  return true;
}

bool Parser::Impl::arg_string(std::string* out, const char* what) {
  Token& t = lex->peek();
  if (t.kind == TokKind::Request || t.kind == TokKind::End) {
    error_req(std::string("missing ") + what, ErrorCode::MissingData);
    return false;
  }
  bool bracket = false;
  if (t.kind == TokKind::ArrayBegin) {
    lex->next();
    bracket = true;
  }
  Token& x = lex->next();
  if (x.kind != TokKind::String) {
    if (x.kind == TokKind::Error) error_at(x, x.message, x.code);
    else error_at(x, req_name() + ": expected a string for " + what + ", found " + describe_token(x));
    return false;
  }
  *out = x.str;
  if (bracket) {
    Token& c = lex->next();
    if (c.kind != TokKind::ArrayEnd) {
      error_at(c, req_name() + ": expected one string for " + what + " (missing ']')");
      return false;
    }
  }
  return true;
}

bool Parser::Impl::arg_handle(std::string* out, const char* what) {
  Token& t = lex->peek();
  if (t.kind == TokKind::String || (t.kind == TokKind::ArrayBegin)) {
    // A string handle, or a one-element array of either kind.
    if (t.kind == TokKind::String) return arg_string(out, what);
  }
  if (t.kind == TokKind::Int || t.kind == TokKind::Float || t.kind == TokKind::ArrayBegin ||
      t.kind == TokKind::FloatArray) {
    if (t.kind == TokKind::ArrayBegin) {
      // Peek past '[' is not possible with one token of lookahead: read it here.
      lex->next();
      Token& x = lex->next();
      std::string value;
      if (x.kind == TokKind::String) value = x.str;
      else if (x.kind == TokKind::Int) value = std::to_string(x.ival);
      else {
        error_at(x, req_name() + ": expected a handle for " + what + ", found " + describe_token(x));
        return false;
      }
      Token& c = lex->next();
      if (c.kind != TokKind::ArrayEnd) {
        error_at(c, req_name() + ": expected one value for " + what + " (missing ']')");
        return false;
      }
      *out = value;
      return true;
    }
    int v;
    if (!arg_int(&v, what)) return false;
    *out = std::to_string(v);
    return true;
  }
  return arg_string(out, what);
}

// The shape every array argument shares: "missing" at the request's end; `bare` takes what may
// stand without brackets (a binary float array, a lone number or string); else after a '['
// `fast` may take a run of plain values at once, then `element` takes one token at a time and
// `over` reports a limit after each. Anything else is "expected an array of <kind>" outside the
// brackets and "array of <kind> ... holds" inside.
template <class Bare, class Fast, class Element, class Over>
bool Parser::Impl::read_array(const char* kind, const char* what, Bare bare, Fast fast, Element element,
                              Over over) {
  Token& t = lex->peek();
  if (t.kind == TokKind::Request || t.kind == TokKind::End) {
    error_req(std::string("missing ") + what, ErrorCode::MissingData);
    return false;
  }
  if (const Took b = bare(t); b != Took::No) return b == Took::Yes;
  if (t.kind != TokKind::ArrayBegin) {
    Token& x = lex->next();
    if (x.kind == TokKind::Error) error_at(x, x.message, x.code);
    else error_at(x, req_name() + ": expected an array of " + kind + " for " + what + ", found " +
                         describe_token(x));
    return false;
  }
  lex->next();
  fast();
  for (;;) {
    Token& x = lex->peek();
    if (x.kind == TokKind::ArrayEnd) {
      lex->next();
      return true;
    }
    const Took e = element(x);
    if (e == Took::No && (x.kind == TokKind::Request || x.kind == TokKind::End)) {
      error_at(x, req_name() + ": unterminated array for " + what + " (missing ']')");
      return false;
    }
    lex->next();
    if (e == Took::Failed) return false;  // reported
    if (e == Took::No) {
      if (x.kind == TokKind::Error) error_at(x, x.message, x.code);
      else error_at(x, req_name() + ": array of " + kind + " for " + what + " holds " + describe_token(x));
      return false;
    }
    if (over()) return false;
  }
}

bool Parser::Impl::arg_float_array(std::vector<float>* out, const char* what) {
  out->clear();
  const size_t limit = opts.max_array_values;
  auto bare = [&](Token& t) {
    if (t.kind == TokKind::FloatArray) {
      Token& a = lex->next();
      if (a.count > limit) {
        error_at(a, req_name() + ": array of " + std::to_string(a.count) + " values exceeds the limit",
                 ErrorCode::Limit);
        return Took::Failed;
      }
      out->resize(a.count);
      for (size_t i = 0; i < a.count; ++i) {
        float f = decode_be_float(a.raw + 4 * i);
        if (!std::isfinite(f)) {
          error_at(a, req_name() + ": " + what + " holds a NaN or infinite value", ErrorCode::Range);
          return Took::Failed;
        }
        (*out)[i] = f;
      }
      return Took::Yes;
    }
    if (t.kind != TokKind::Int && t.kind != TokKind::Float) return Took::No;
    Token& x = lex->next();
    out->push_back(x.kind == TokKind::Int ? float(x.ival) : float(x.fval));
    return Took::Yes;
  };
  auto element = [&](Token& x) {
    if (x.kind == TokKind::Float) out->push_back(float(x.fval));
    else if (x.kind == TokKind::Int) out->push_back(float(x.ival));
    else return Took::No;
    return Took::Yes;
  };
  auto over = [&] {
    if (out->size() <= limit) return false;
    error_req(std::string(what) + ": array of more than " + std::to_string(limit) + " values exceeds the limit",
              ErrorCode::Limit);
    return true;
  };
  return read_array("numbers", what, bare, [&] { lex->scan_floats(*out, limit + 1); }, element, over);
}

bool Parser::Impl::arg_int_array(std::vector<int>* out, const char* what) {
  out->clear();
  auto push = [&](double v, const Token& at) -> bool {
    if (v != std::floor(v)) {
      error_at(at, req_name() + ": " + what + " must hold integers, found " + fmt_number(v));
      return false;
    }
    if (v < double(std::numeric_limits<int>::min()) ||
        v > double(std::numeric_limits<int>::max())) {
      error_at(at, req_name() + ": integer " + fmt_number(v) + " in " + what + " is out of range",
               ErrorCode::Range);
      return false;
    }
    out->push_back(int(v));
    return true;
  };
  auto bare = [&](Token& t) {
    if (t.kind == TokKind::FloatArray) {
      Token& a = lex->next();
      if (a.count > opts.max_array_values) {
        error_at(a, req_name() + ": array exceeds the limit", ErrorCode::Limit);
        return Took::Failed;
      }
      for (size_t i = 0; i < a.count; ++i) {
        float f = decode_be_float(a.raw + 4 * i);
        if (!std::isfinite(f) || !push(f, a)) {
          if (!std::isfinite(f)) error_at(a, req_name() + ": " + what + " holds a NaN", ErrorCode::Range);
          return Took::Failed;
        }
      }
      return Took::Yes;
    }
    if (t.kind != TokKind::Int && t.kind != TokKind::Float) return Took::No;
    Token& x = lex->next();
    return push(x.kind == TokKind::Int ? double(x.ival) : x.fval, x) ? Took::Yes : Took::Failed;
  };
  auto element = [&](Token& x) {
    if (x.kind == TokKind::Int) {
      if (x.ival < std::numeric_limits<int>::min() || x.ival > std::numeric_limits<int>::max()) {
        error_at(x, req_name() + ": integer " + std::to_string(x.ival) + " in " + what + " is out of range",
                 ErrorCode::Range);
        return Took::Failed;
      }
      out->push_back(int(x.ival));
      return Took::Yes;
    }
    if (x.kind == TokKind::Float) return push(x.fval, x) ? Took::Yes : Took::Failed;
    return Took::No;
  };
  auto over = [&] {
    if (out->size() <= opts.max_array_values) return false;
    error_req(std::string(what) + ": array exceeds the limit of " + std::to_string(opts.max_array_values) +
                  " values",
              ErrorCode::Limit);
    return true;
  };
  return read_array("integers", what, bare, [&] { lex->scan_ints(*out, opts.max_array_values + 1); }, element,
                    over);
}

bool Parser::Impl::arg_string_array(std::vector<std::string>* out, const char* what) {
  out->clear();
  auto bare = [&](Token& t) {
    if (t.kind != TokKind::String) return Took::No;
    out->push_back(lex->next().str);
    return Took::Yes;
  };
  size_t bytes = 0;
  auto element = [&](Token& x) {
    if (x.kind != TokKind::String) return Took::No;
    bytes += x.str.size();
    out->push_back(x.str);
    return Took::Yes;
  };
  auto over = [&] {
    if (out->size() <= opts.max_array_values && bytes <= opts.max_file_bytes) return false;
    error_req(std::string(what) + ": array exceeds the limit", ErrorCode::Limit);
    return true;
  };
  return read_array("strings", what, bare, [] {}, element, over);
}

bool Parser::Impl::arg_floats(float* out, size_t n, const char* what) {
  Token& t = lex->peek();
  if (t.kind == TokKind::ArrayBegin || t.kind == TokKind::FloatArray) {
    std::vector<float>& v = floats[5];
    if (!arg_float_array(&v, what)) return false;
    if (v.size() != n) {
      error_req(std::string("expected ") + std::to_string(n) + " values for " + what + ", found " +
                    std::to_string(v.size()),
                ErrorCode::Syntax);
      return false;
    }
    std::copy(v.begin(), v.end(), out);
    return true;
  }
  for (size_t i = 0; i < n; ++i)
    if (!arg_float(&out[i], what)) return false;
  return true;
}

// ---- parameter lists ----

bool Parser::Impl::resolve_param_type(std::string_view token, Param& p, ParamContext ctx,
                                      bool* inferred, const Token& at) {
  *inferred = false;
  Declaration d;
  bool inline_decl = token.find_first_of(" \t\n") != std::string_view::npos;
  if (inline_decl) {
    std::string name, err;
    if (!parse_declaration(token, &d, &name, &err)) {
      error_at(at, req_name() + ": bad inline declaration \"" + std::string(token.substr(0, 80)) +
                       "\": " + err,
               ErrorCode::BadToken);
      return false;
    }
    p.name = std::move(name);
    p.inline_declared = true;
  } else {
    p.name = std::string(token);
    const Declaration* found = find_declaration(p.name);
    if (!found) {
      if (ctx == ParamContext::Primitive) {
        error_at(at, req_name() + ": undeclared parameter \"" + p.name.substr(0, 80) +
                         "\" (declare it with Declare or inline, e.g. \"varying float " +
                         p.name.substr(0, 80) + "\")",
                 ErrorCode::BadToken);
        return false;
      }
      *inferred = true;
      p.inferred_type = true;
      return true;
    }
    d = *found;
  }
  p.storage = d.storage;
  p.type = d.type;
  p.array_size = d.array_size;
  p.components = type_components(d.type, opt.ncomps);
  return true;
}

bool Parser::Impl::read_param_value(Param& p, const Token& name_tok, bool inferred,
                                    ParamContext ctx) {
  std::string what = "parameter \"" + p.name.substr(0, 80) + "\"";
  Token& t = lex->peek();
  if (t.kind == TokKind::Request || t.kind == TokKind::End) {
    error_at(name_tok, req_name() + ": " + what + " has no value", ErrorCode::MissingData);
    return false;
  }
  if (inferred) {
    // Strings or numbers, whichever the values are.
    bool strings_first = t.kind == TokKind::String;
    if (t.kind == TokKind::ArrayBegin) {
      lex->next();
      Token& first = lex->peek();
      strings_first = first.kind == TokKind::String;
      // Re-read as an array body: collect values until ']'.
      std::vector<double>& nums = scratch_numbers;
      nums.clear();
      bool all_int = true;
      for (;;) {
        Token& x = lex->peek();
        if (x.kind == TokKind::ArrayEnd) {
          lex->next();
          break;
        }
        if (x.kind == TokKind::Request || x.kind == TokKind::End) {
          error_at(x, req_name() + ": unterminated array for " + what + " (missing ']')");
          return false;
        }
        Token& v = lex->next();
        if (strings_first && v.kind == TokKind::String) {
          p.strings.push_back(v.str);
        } else if (!strings_first && (v.kind == TokKind::Int || v.kind == TokKind::Float)) {
          all_int &= v.kind == TokKind::Int && v.ival >= std::numeric_limits<int>::min() &&
                     v.ival <= std::numeric_limits<int>::max();
          nums.push_back(v.kind == TokKind::Int ? double(v.ival) : v.fval);
        } else if (v.kind == TokKind::Error) {
          error_at(v, v.message, v.code);
          return false;
        } else {
          error_at(v, req_name() + ": array for " + what + " mixes strings and numbers");
          return false;
        }
        if (nums.size() + p.strings.size() > opts.max_array_values) {
          error_at(v, req_name() + ": array for " + what + " exceeds the limit", ErrorCode::Limit);
          return false;
        }
      }
      if (strings_first) {
        p.type = ParamType::String;
        p.array_size = int(std::max<size_t>(1, p.strings.size()));
      } else if (all_int && ctx == ParamContext::Option && !nums.empty()) {
        p.type = ParamType::Integer;
        for (double d : nums) p.ints.push_back(int(d));
        p.array_size = int(nums.size());
      } else {
        p.type = ParamType::Float;
        for (double d : nums) p.floats.push_back(float(d));
        p.array_size = int(std::max<size_t>(1, nums.size()));
      }
      p.components = 1;
      return true;
    }
    if (t.kind == TokKind::FloatArray) {
      p.type = ParamType::Float;
      if (!arg_float_array(&p.floats, what.c_str())) return false;
      p.array_size = int(std::max<size_t>(1, p.floats.size()));
      return true;
    }
    Token& v = lex->next();
    if (v.kind == TokKind::String) {
      p.type = ParamType::String;
      p.strings.push_back(v.str);
    } else if (v.kind == TokKind::Int && ctx == ParamContext::Option &&
               v.ival >= std::numeric_limits<int>::min() &&
               v.ival <= std::numeric_limits<int>::max()) {
      p.type = ParamType::Integer;
      p.ints.push_back(int(v.ival));
    } else if (v.kind == TokKind::Int || v.kind == TokKind::Float) {
      p.type = ParamType::Float;
      p.floats.push_back(v.kind == TokKind::Int ? float(v.ival) : float(v.fval));
    } else {
      if (v.kind == TokKind::Error) error_at(v, v.message, v.code);
      else error_at(v, req_name() + ": bad value for " + what + ": " + describe_token(v));
      return false;
    }
    p.array_size = 1;
    p.components = 1;
    return true;
  }
  // Declared type: the values must be of its kind.
  bool want_strings = p.type == ParamType::String;
  bool have_strings = t.kind == TokKind::String;
  if (t.kind == TokKind::ArrayBegin) {
    lex->next();
    auto mismatch = [&](const Token& at, bool strings) {
      error_at(at, req_name() + ": " + what + " is declared " +
                       std::string(storage_class_name(p.storage)) + " " +
                       std::string(param_type_name(p.type)) + " but given " +
                       (strings ? "strings" : "numbers"),
               ErrorCode::BadToken);
      return false;
    };
    if (want_strings) {
      for (;;) {
        Token& x = lex->next();
        if (x.kind == TokKind::ArrayEnd) return true;
        if (x.kind != TokKind::String) {
          if (x.kind == TokKind::Error) error_at(x, x.message, x.code);
          else if (x.kind == TokKind::Int || x.kind == TokKind::Float) return mismatch(x, false);
          else error_at(x, req_name() + ": array of strings for " + what + " holds " +
                               describe_token(x));
          return false;
        }
        p.strings.push_back(x.str);
        if (p.strings.size() > opts.max_array_values) {
          error_at(x, req_name() + ": array exceeds the limit", ErrorCode::Limit);
          return false;
        }
      }
    }
    bool ints = p.type == ParamType::Integer || p.type == ParamType::Bool;
    std::vector<float>& fv = p.floats;
    const size_t limit = opts.max_array_values;
    if (ints) lex->scan_ints(p.ints, limit + 1);
    else lex->scan_floats(fv, limit + 1);
    for (;;) {
      if (fv.size() + p.ints.size() > limit) {
        error_req(what + ": array exceeds the limit of " + std::to_string(limit) + " values",
                  ErrorCode::Limit);
        return false;
      }
      Token& x = lex->peek();
      if (x.kind == TokKind::Request || x.kind == TokKind::End) {
        error_at(x, req_name() + ": unterminated array for " + what + " (missing ']')");
        return false;  // the request keyword stays for the main loop
      }
      lex->next();
      if (x.kind == TokKind::Float) {
        if (ints) {
          if (x.fval != std::floor(x.fval) || std::fabs(x.fval) > 2147483647.0) {
            error_at(x, req_name() + ": " + what + " must hold integers, found " +
                            fmt_number(x.fval));
            return false;
          }
          p.ints.push_back(int(x.fval));
        } else {
          fv.push_back(float(x.fval));
        }
      } else if (x.kind == TokKind::Int) {
        if (ints) {
          if (x.ival < std::numeric_limits<int>::min() || x.ival > std::numeric_limits<int>::max()) {
            error_at(x, req_name() + ": integer in " + what + " is out of range", ErrorCode::Range);
            return false;
          }
          p.ints.push_back(int(x.ival));
        } else {
          fv.push_back(float(x.ival));
        }
      } else if (x.kind == TokKind::ArrayEnd) {
        return true;
      } else if (x.kind == TokKind::String) {
        return mismatch(x, true);
      } else {
        if (x.kind == TokKind::Error) error_at(x, x.message, x.code);
        else if (x.kind == TokKind::Request || x.kind == TokKind::End)
          error_at(x, req_name() + ": unterminated array for " + what + " (missing ']')");
        else error_at(x, req_name() + ": array of numbers for " + what + " holds " +
                             describe_token(x));
        return false;
      }
    }
  }
  if ((t.kind == TokKind::Int || t.kind == TokKind::Float || t.kind == TokKind::FloatArray) &&
      want_strings) {
    error_at(t, req_name() + ": " + what + " is declared string but given numbers",
             ErrorCode::BadToken);
    return false;
  }
  if (have_strings && !want_strings) {
    error_at(t, req_name() + ": " + what + " is declared " +
                    std::string(storage_class_name(p.storage)) + " " +
                    std::string(param_type_name(p.type)) + " but given strings",
             ErrorCode::BadToken);
    return false;
  }
  if (want_strings) return arg_string_array(&p.strings, what.c_str());
  if (p.type == ParamType::Integer || p.type == ParamType::Bool)
    return arg_int_array(&p.ints, what.c_str());
  return arg_float_array(&p.floats, what.c_str());
}

bool Parser::Impl::read_params(ParamContext ctx) {
  params.clear();
  param_offsets.clear();
  for (;;) {
    Token& t = lex->peek();
    if (t.kind == TokKind::Request || t.kind == TokKind::End) return true;
    Token& nt = lex->next();
    if (nt.kind != TokKind::String) {
      if (nt.kind == TokKind::Error) error_at(nt, nt.message, nt.code);
      else error_at(nt, req_name() + ": expected a parameter name (a string), found " +
                            describe_token(nt));
      return false;
    }
    std::string token = nt.str;
    Token name_tok;  // a copy: the lexer reuses its slots
    name_tok.kind = nt.kind;
    name_tok.line = nt.line;
    name_tok.col = nt.col;
    name_tok.offset = nt.offset;
    Param& p = params.add();
    p.loc = loc_of(nt);
    param_offsets.push_back(nt.offset);
    bool inferred = false;
    if (!resolve_param_type(token, p, ctx, &inferred, name_tok)) return false;
    // Duplicates: a linear scan for the usual short lists, a hash set for long ones.
    bool dup = false;
    if (params.size() <= 32) {
      for (size_t i = 0; i + 1 < params.size() && !dup; ++i) dup = params[i].name == p.name;
    } else {
      if (params.size() == 33) {
        seen_names.clear();
        for (size_t i = 0; i + 1 < params.size(); ++i) seen_names.insert(params[i].name);
      }
      dup = !seen_names.insert(p.name).second;
    }
    if (!read_param_value(p, name_tok, inferred, ctx)) return false;
    if (dup) {
      // As PRMan does: the last one wins, in the place of the first.
      report(Severity::Warning, ErrorCode::Consistency, loc_of(name_tok), name_tok.offset,
             req_name() + ": parameter \"" + params[params.size() - 1].name.substr(0, 80) +
                 "\" given twice, the last value is used");
      size_t last = params.size() - 1;
      size_t first = 0;
      while (params[first].name != params[last].name) ++first;
      std::swap(params[first], params[last]);
      param_offsets[first] = param_offsets[last];
      params.pop_back();
      param_offsets.pop_back();
    }
  }
}

bool Parser::Impl::validate_counts(const ClassCounts& counts) {
  for (size_t index = 0; index < params.size(); ++index) {
    const Param& p = params[index];
    if (p.inferred_type) continue;
    size_t items = 1;
    switch (p.storage) {
      case StorageClass::Constant: items = counts.constant; break;
      case StorageClass::Uniform: items = counts.uniform; break;
      case StorageClass::Varying: items = counts.varying; break;
      case StorageClass::Vertex: items = counts.vertex; break;
      case StorageClass::FaceVarying: items = counts.facevarying; break;
      case StorageClass::FaceVertex: items = counts.facevertex; break;
    }
    size_t per = size_t(p.components) * size_t(p.array_size);
    size_t expected = items * per;
    if (p.value_count() > expected) {
      // Extra values: what is needed is used.
      report(Severity::Warning, ErrorCode::Consistency, p.loc, param_offsets[index],
             req_name() + ": parameter \"" + p.name + "\" has " +
                 std::to_string(p.value_count()) + " values, expected " +
                 std::to_string(expected) + ": the extra values are ignored");
      Param& m = params[index];
      if (!m.floats.empty()) m.floats.resize(expected);
      if (!m.ints.empty()) m.ints.resize(expected);
      if (!m.strings.empty()) m.strings.resize(expected);
      continue;
    }
    if (p.value_count() != expected) {
      std::string decl = std::string(storage_class_name(p.storage)) + " " +
                         std::string(param_type_name(p.type));
      if (p.array_size > 1) decl += "[" + std::to_string(p.array_size) + "]";
      std::string detail = per == 1 ? std::to_string(items) + " " +
                                          std::string(storage_class_name(p.storage))
                                    : std::to_string(items) + " " +
                                          std::string(storage_class_name(p.storage)) + " x " +
                                          std::to_string(per);
      report(Severity::Error, ErrorCode::Consistency, p.loc, param_offsets[index],
             req_name() + ": parameter \"" + p.name + "\" (" + decl + ") has " +
                 std::to_string(p.value_count()) + " values, expected " +
                 std::to_string(expected) + " (" + detail + ")");
      return false;
    }
  }
  return true;
}

bool Parser::Impl::validate_uniform_params(bool shader) {
  if (shader) {
    for (size_t i = 0; i < params.size(); ++i) {
      Param& p = params[i];
      if (p.inferred_type || p.inline_declared || !builtin_declared(p.name)) continue;
      size_t per = size_t(p.components) * size_t(p.array_size);
      if (p.value_count() == per) continue;
      p.inferred_type = true;
      p.components = 1;
      p.array_size = int(std::max<size_t>(1, p.value_count()));
    }
  }
  return validate_counts(ClassCounts{});
}

bool Parser::Impl::require_param(std::string_view name) {
  if (params.has(name)) return true;
  error_req("required parameter \"" + std::string(name) + "\" is missing", ErrorCode::MissingData);
  return false;
}

}  // namespace ribparse
