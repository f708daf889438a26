// The expression language of conditional RIB (IfBegin "expr" / ElseIf "expr"):
//   expr    := or ;  or := and ('||' and)* ;  and := cmp ('&&' cmp)*
//   cmp     := unary [('==' | '!=' | '<' | '<=' | '>' | '>=' | '=~') unary]
//   unary   := '!' unary | '-' unary | primary
//   primary := number | 'string' | "string" | $name | ${name} | '(' expr ')'
//            | defined(name) | concat(expr, ...) | true | false | bareword (a string)
// $category:name reads the value of Attribute "category" "name" (innermost first) or else
// Option "category" "name"; $name alone means $user:name; $Frame is the current frame number.
// '=~' matches a glob pattern (* ? [set]). A number is true when non-zero, a string when
// non-empty; an undefined variable is the empty string.
#pragma once

#include <functional>
#include <string>
#include <string_view>

namespace ribparse::detail {

struct Value {
  bool is_string = false;
  double num = 0;
  std::string str;
};

using ValueLookup = std::function<const Value*(std::string_view name)>;

// False with *error set on a malformed expression.
bool evaluate_condition(std::string_view expr, const ValueLookup& lookup, bool* result,
                        std::string* error);

bool glob_match(std::string_view pattern, std::string_view text);

}  // namespace ribparse::detail
