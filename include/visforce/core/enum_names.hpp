#pragma once
// Names of the enumerations a scenario file spells out. Each such enum E has one table of
// {value, name} pairs next to it, found through `enum_names(E)`; reading, writing and the
// "must be one of" messages all go through these functions, so a name is written down once.
#include <optional>
#include <string>
#include <string_view>

namespace visforce {

template <class E>
struct EnumName {
  E value;
  const char* name;
};

template <class E>
concept NamedEnum = requires(E e) { enum_names(e); };

/// The name of `value` in its table ("invalid" for a value outside the enumeration).
template <NamedEnum E>
constexpr const char* to_string(E value) {
  for (const auto& entry : enum_names(value)) {
    if (entry.value == value) return entry.name;
  }
  return "invalid";
}

/// The value named `name`, or nullopt when no entry has that name.
template <NamedEnum E>
constexpr std::optional<E> parse_enum(std::string_view name) {
  for (const auto& entry : enum_names(E{})) {
    if (name == entry.name) return entry.value;
  }
  return std::nullopt;
}

/// Every name of E in table order, joined by `separator`: "static | line | sine".
template <NamedEnum E>
std::string enum_choices(std::string_view separator = " | ") {
  std::string out;
  for (const auto& entry : enum_names(E{})) {
    if (!out.empty()) out += separator;
    out += entry.name;
  }
  return out;
}

}  // namespace visforce
