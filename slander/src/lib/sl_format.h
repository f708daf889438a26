// SL printf()/format()/concat() formatting (RISpec 3.2.1 §15.5).
//
// The VM gathers one point's argument values into FormatValues and calls sl_format() per active
// point (printf prints one line per shaded point, format() yields a varying string).
//
// Conversions: %f %e %g (float, C semantics), %d %i (float truncated toward zero), %x %o
// (integer hex/octal), %s (string; a number prints as %g), %c (color), %p (point, vector, normal),
// %m (matrix), %% (a percent sign). Flags "-+ 0#", width and precision are accepted on every
// conversion, including '*' taken from a float argument.
// Triples and matrices print as their components separated by single spaces, each formatted with
// the conversion's flags/width/precision using %f (default precision 6): %c of (1,0.5,0) gives
// "1.000000 0.500000 0.000000" (the Aqsis / BMRT convention); %m gives 16 numbers, row by row.
// A float given to %c/%p/%m prints as the triple/matrix it promotes to; a triple given to %f
// prints its three components. Escapes (\n, \t) are the lexer's job, not this function's.
// Faults (reported, output still defined): too few arguments ("<missing>" is written), a string
// given to a numeric conversion or a number to %s with a type mismatch, unknown conversion
// characters (copied literally), more arguments than conversions.
#pragma once

#include <Imath/ImathMatrix.h>
#include <Imath/ImathVec.h>

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "lib_common.h"

namespace slander::lib {

struct FormatValue {
  enum class Type : std::uint8_t { Float, Triple, Matrix, String };
  Type type = Type::Float;
  float f = 0.0f;
  Imath::V3f v{0.0f};
  Imath::M44f m;
  std::string_view s;

  static FormatValue of_float(float x) { FormatValue r; r.type = Type::Float; r.f = x; return r; }
  static FormatValue of_triple(const Imath::V3f& x) {
    FormatValue r; r.type = Type::Triple; r.v = x; return r;
  }
  static FormatValue of_matrix(const Imath::M44f& x) {
    FormatValue r; r.type = Type::Matrix; r.m = x; return r;
  }
  static FormatValue of_string(std::string_view x) {
    FormatValue r; r.type = Type::String; r.s = x; return r;
  }
};

std::string sl_format(std::string_view pattern, std::span<const FormatValue> args,
                      const FaultSink& fault = {});

std::string sl_concat(std::span<const std::string_view> parts);

}  // namespace slander::lib
