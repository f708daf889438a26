// SL value types as the VM sees them: a base type, an optional array length, and the storage
// class. The one-letter type codes are those of builtins.def and docs/bytecode.md.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace slander {

enum class BaseType : std::uint8_t { Float, Point, Vector, Normal, Color, Matrix, String, Void };

enum class ShaderType : std::uint8_t { Surface, Displacement, Light, Volume, Imager };

struct TypeSpec {
  BaseType base = BaseType::Float;
  int array_len = 0;  // 0 = not an array

  bool is_array() const { return array_len > 0; }
  bool is_triple() const {
    return base == BaseType::Point || base == BaseType::Vector || base == BaseType::Normal ||
           base == BaseType::Color;
  }
  bool is_pointlike() const {
    return base == BaseType::Point || base == BaseType::Vector || base == BaseType::Normal;
  }
  // Floats per element: 1, 3 (triples), 16 (matrix); strings and void 0.
  int ncomp() const {
    switch (base) {
      case BaseType::Float: return 1;
      case BaseType::Matrix: return 16;
      case BaseType::String: case BaseType::Void: return 0;
      default: return 3;
    }
  }
  int elements() const { return array_len > 0 ? array_len : 1; }
  friend bool operator==(const TypeSpec&, const TypeSpec&) = default;
};

char type_code(BaseType b);                       // 'f' 'p' 'v' 'n' 'c' 'm' 's' 'x'
std::optional<BaseType> base_from_code(char c);
std::string_view base_name(BaseType b);           // "float", "point", ...
std::optional<BaseType> base_from_name(std::string_view name);
std::string type_name(const TypeSpec& t);         // "float", "color[3]"
std::string_view shader_type_name(ShaderType t);  // "surface", ...
std::optional<ShaderType> shader_type_from_name(std::string_view name);

}  // namespace slander
