// The storage pass: after lowering, decides which inferred symbols are varying, by value
// dependence (a symbol written from a varying operand) and control dependence (a variable
// written while the mask can be partial: under a varying if/loop condition, inside a lighting
// construct, after a break/continue/return that not every point took) iterated to a fixed point
// over the lowered code. It also finds the writes of fixed-uniform symbols that the rules reject
// (a varying value) or warn about (a write under a mask made partial inside the variable's scope).
#pragma once

#include <vector>

#include "ir.h"

namespace giles {

struct StorageInfo {
  // Per symbol of the program:
  std::vector<unsigned char> inferred;  // storage may be raised to varying (inferred locals, temps)
  std::vector<unsigned char> control;   // control dependence raises it (variables, return values)
  std::vector<int> decl_pc;             // first pc of the variable's scope (-1: the whole program)
};

struct StorageFinding {
  size_t pc;
  int sym;
  bool varying_value;  // true: a varying value into a uniform symbol (error); false: partial mask
};

// Updates prog.syms[*].varying; returns the findings in code order.
std::vector<StorageFinding> infer_storage(Program& prog, const StorageInfo& info);

}  // namespace giles
