// slander/opcodes.def as giles reads it: each opcode's operand signature, decoded once.
#pragma once

#include <map>
#include <string>

namespace giles {

// Opcode name -> its operand signature with the spaces removed ("wrr", "r*", ...; the letters of
// opcodes.def: w written, m read and written, r read, l label, s string, i integer, b built-in,
// * variadic).
const std::map<std::string, std::string>& op_signatures();

}  // namespace giles
