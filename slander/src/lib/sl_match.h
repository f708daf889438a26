// SL match(pattern, subject) (RISpec 3.2.1 §15.5): POSIX extended regular expression search.
//
// Our own matcher rather than std::regex, because std::regex backtracks (exponential time on
// patterns like (a*)*b) and recurses per character (stack overflow on long subjects). A pattern
// is compiled once to a small NFA program and run with a Pike VM: time O(|pattern| · |subject|),
// memory O(|pattern|), no recursion at match time, so match() can never hang or crash.
//
// Syntax (POSIX ERE): literals, '.', bracket expressions [abc] [^a-z] with [:alpha:] style
// classes, anchors ^ $, grouping ( ), alternation |, repetition * + ? {m} {m,} {m,n}, and
// backslash escapes of special characters. Limits: pattern ≤ 4096 characters, repetition counts
// ≤ 255, compiled program ≤ 65536 instructions; beyond them compile() fails with a message.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "lib_common.h"

namespace slander::lib {

class Regex {
 public:
  // nullopt with *error set on a malformed or over-limit pattern.
  static std::optional<Regex> compile(std::string_view pattern, std::string* error = nullptr);
  // True if the pattern matches anywhere in subject (unless anchored with ^).
  bool search(std::string_view subject) const;

  struct Inst;  // compiled program instruction (defined in sl_match.cpp)
  Regex(const Regex&);
  Regex& operator=(const Regex&);
  Regex(Regex&&) noexcept;
  Regex& operator=(Regex&&) noexcept;
  ~Regex();

 private:
  Regex();
  std::vector<Inst> program_;
  std::vector<std::uint64_t> class_bits_;  // 4 words (256 bits) per bracket expression
};

// SL match(): 1 if found, 0 if not; a bad pattern is reported through fault and gives 0.
float sl_match(std::string_view pattern, std::string_view subject, const FaultSink& fault = {});

}  // namespace slander::lib
