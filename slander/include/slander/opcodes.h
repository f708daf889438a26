// The opcode enum and its table (generated from opcodes.def): names, operand signatures, flags.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

namespace slander {

enum class Op : std::uint8_t {
#define OP(name, sig, flags) op_##name,
#include "slander/opcodes.def"
#undef OP
};

inline constexpr int kOpCount = 0
#define OP(name, sig, flags) +1
#include "slander/opcodes.def"
#undef OP
    ;

std::string_view op_name(Op op);
std::string_view op_signature(Op op);  // e.g. "w r r"
int op_flags(Op op);                   // OPF_* bits
std::optional<Op> op_from_name(std::string_view name);

}  // namespace slander
