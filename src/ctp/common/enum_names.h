#pragma once
/// One table per enum gives its names: to_string, parsing with an error that lists the choices,
/// and the parameter declarations (common/params.h) all read it.
///
///   inline constexpr NamedValue<Arm> kArmNames[] = {{Arm::north, "north"}, ...};
///   constexpr std::span<const NamedValue<Arm>> enum_names(Arm) { return kArmNames; }
///
/// `enum_names` is found by argument-dependent lookup, so it sits in the enum's namespace.

#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "ctp/common/error.h"

namespace ctp {

template <typename E>
struct NamedValue {
  E value;
  std::string_view name;
};

/// The enum's name table (by argument-dependent lookup of `enum_names`).
template <typename E>
constexpr auto names_of() {
  return enum_names(E{});
}

/// The name of `v`; "?" for a value outside the table.
template <typename E>
constexpr std::string_view name_of(E v) {
  for (const auto& n : names_of<E>()) {
    if (n.value == v) return n.name;
  }
  return "?";
}

/// The value named `text`, if any.
template <typename E>
constexpr std::optional<E> find_named(std::string_view text) {
  for (const auto& n : names_of<E>()) {
    if (n.name == text) return n.value;
  }
  return std::nullopt;
}

/// "a, b or c": the names, for messages.
template <typename E>
std::string choices_of() {
  const auto names = names_of<E>();
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += i + 1 == names.size() ? " or " : ", ";
    out += names[i].name;
  }
  return out;
}

/// The value named `text`; else throws InvalidInputError "field: 'text'; expected a, b or c".
template <typename E>
E parse_named(std::string_view text, const std::string& field) {
  if (const auto v = find_named<E>(text)) return *v;
  throw InvalidInputError(field + ": '" + std::string(text) + "'; expected " + choices_of<E>());
}

}  // namespace ctp
