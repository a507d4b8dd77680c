#pragma once
/// Parameters declared once. A parameter struct lists its fields in one member template,
///
///   template <typename V> void describe(V& v) {
///     v.field(step_s, {.name = "step_s", .unit = "s", .doc = "decision period", .range = between(0.01, 5.0)});
///     v.group(reward, {.name = "reward", .doc = "reward weights"});   // a nested section
///     v.flatten(shield);                                              // its fields at this level
///   }
///
/// and that one list drives reading files (io/params_yaml.h), validation (validate() below),
/// JSON output (io/params_json.h) and the reference tables of the docs (params_doc.h), so that a
/// field cannot be parsed, bounded or printed differently in two places (after Drake's
/// `Serialize(Archive*)`). Constraints between fields go in an optional member
/// `void check_relations(const std::string& where) const`, called by validate() after the ranges.
///
/// Field types: bool, the integer types, double, std::string, enums with a name table
/// (common/enum_names.h), std::optional of those, and std::vector of those (lists).

#include <charconv>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "ctp/common/enum_names.h"
#include "ctp/common/error.h"

namespace ctp::params {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// The values a number may take; an open end excludes its bound.
struct Range {
  double lo = -kInf;
  double hi = kInf;
  bool lo_open = false;
  bool hi_open = false;

  constexpr bool contains(double v) const {
    if (std::isnan(v)) return false;
    if (lo_open ? !(v > lo) : !(v >= lo)) return false;
    return hi_open ? v < hi : v <= hi;
  }
  constexpr bool bounded() const { return lo != -kInf || hi != kInf; }
};
constexpr Range between(double lo, double hi) { return {lo, hi, false, false}; }
constexpr Range at_least(double lo) { return {lo, kInf, false, false}; }
constexpr Range above(double lo) { return {lo, kInf, true, false}; }
constexpr Range above_to(double lo, double hi) { return {lo, hi, true, false}; }  ///< (lo, hi]
constexpr Range from_below(double lo, double hi) { return {lo, hi, false, true}; }  ///< [lo, hi)

/// What a declaration says about one field.
struct Spec {
  std::string_view name;
  std::string_view unit = "";  ///< SI unit as written in docs ("m", "m/s", "m/s^2", "s", "ms"); "" for none
  std::string_view doc = "";   ///< one line: what it is and why it has its default
  Range range = {};            ///< numbers, and each entry of a list of numbers
  std::size_t min_items = 0;   ///< lists: how many entries at least...
  std::size_t max_items = 0;   ///< ...and at most (0: no list bound; every list field should set one)
  std::string_view unset = ""; ///< optionals: what leaving the field out means
};

/// The shortest decimal text that reads back as `v` ("0.5", "1e+12", "inf").
inline std::string format_number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

/// "0.01 to 5 s", ">= 0 m", "> 0 s", "in [0, 1)": a range as the docs and the errors write it.
inline std::string describe_range(const Range& r, std::string_view unit) {
  std::string u;
  if (unit == "reward") {
    u = " (reward units)";
  } else if (!unit.empty()) {
    u += ' ';
    u += unit;
  }
  const bool has_lo = r.lo != -kInf, has_hi = r.hi != kInf;
  if (has_lo && has_hi && !r.lo_open && !r.hi_open) return format_number(r.lo) + " to " + format_number(r.hi) + u;
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string.
  std::string out;
  if (has_lo && has_hi) {
    out += "in ";
    out += r.lo_open ? "(" : "[";
    out += format_number(r.lo);
    out += ", ";
    out += format_number(r.hi);
    out += r.hi_open ? ")" : "]";
  } else if (has_lo) {
    out += r.lo_open ? "> " : ">= ";
    out += format_number(r.lo);
  } else if (has_hi) {
    out += r.hi_open ? "< " : "<= ";
    out += format_number(r.hi);
  } else {
    out += "any number";
  }
  out += u;
  return out;
}

template <typename T>
struct is_optional : std::false_type {};
template <typename T>
struct is_optional<std::optional<T>> : std::true_type {};
template <typename T>
struct is_vector : std::false_type {};
template <typename T, typename A>
struct is_vector<std::vector<T, A>> : std::true_type {};

template <typename T>
concept Number = std::is_arithmetic_v<T> && !std::same_as<T, bool>;
template <typename T>
concept Named = std::is_enum_v<T> && requires { enum_names(T{}); };

/// A value as a message quotes it.
template <typename T>
std::string value_text(const T& v) {
  if constexpr (std::same_as<T, bool>) {
    return v ? "true" : "false";
  } else if constexpr (std::floating_point<T>) {
    return format_number(static_cast<double>(v));
  } else if constexpr (Number<T>) {
    return std::to_string(v);
  } else if constexpr (Named<T>) {
    return std::string(name_of(v));
  } else if constexpr (std::same_as<T, std::string>) {
    return "'" + v + "'";
  } else {
    return "(value)";
  }
}

inline std::string join_path(const std::string& where, std::string_view name) {
  if (name.empty()) return where;
  return where.empty() ? std::string(name) : where + "." + std::string(name);
}

/// True for text that is valid UTF-8 (names end up in CSV and JSON files, which require it).
inline bool is_utf8(std::string_view s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    const std::size_t n = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
    if (n == 0 || i + n > s.size()) return false;
    for (std::size_t k = 1; k < n; ++k) {
      if ((static_cast<unsigned char>(s[i + k]) >> 6) != 0x2) return false;
    }
    i += n;
  }
  return true;
}

/// Checks every declared range and list bound, then each struct's check_relations; the first
/// violation throws FieldError naming the field by its path from `where` (e.g. planner.model.step_s).
class RangeChecker {
 public:
  explicit RangeChecker(std::string where) : where_(std::move(where)) {}

  template <typename T>
  void field(const T& value, const Spec& spec) {
    check(value, spec, join_path(where_, spec.name));
  }
  template <typename S>
  void group(S& sub, const Spec& spec) {
    run(sub, join_path(where_, spec.name));
  }
  template <typename S>
  void flatten(S& sub) {
    sub.describe(*this);
    relations(sub, where_);
  }

  /// Ranges of `p`'s fields, nested groups included, then the relations of each struct.
  template <typename S>
  static void run(S& p, const std::string& where) {
    RangeChecker c(where);
    p.describe(c);
    relations(p, where);
  }

 private:
  template <typename S>
  static void relations(const S& p, const std::string& where) {
    if constexpr (requires { p.check_relations(where); }) p.check_relations(where);
  }

  template <typename T>
  static void check(const T& v, const Spec& spec, const std::string& path) {
    if constexpr (Number<T>) {
      if (!spec.range.contains(static_cast<double>(v))) {
        throw FieldError(path, value_text(v), "expected " + describe_range(spec.range, spec.unit));
      }
    } else if constexpr (std::same_as<T, std::string>) {
      if (!is_utf8(v)) throw FieldError(path, "expected UTF-8 text");
    } else if constexpr (is_optional<T>::value) {
      if (v) check(*v, spec, path);
    } else if constexpr (is_vector<T>::value) {
      if (v.size() < spec.min_items || (spec.max_items > 0 && v.size() > spec.max_items)) {
        throw FieldError(path, std::to_string(v.size()) + " entries", "expected " + items_text(spec));
      }
      for (std::size_t i = 0; i < v.size(); ++i) check(v[i], spec, path + "[" + std::to_string(i) + "]");
    }
  }

  static std::string items_text(const Spec& s) {
    if (s.max_items == 0) return "at least " + std::to_string(s.min_items) + " entries";
    return std::to_string(s.min_items) + " to " + std::to_string(s.max_items) + " entries";
  }

  std::string where_;
};

/// Validates `p` as declared (ranges, list sizes, relations); throws FieldError.
template <typename S>
void validate(const S& p, const std::string& where) {
  RangeChecker::run(const_cast<S&>(p), where);  // describe() only reads through a checker
}

/// The keys a section accepts: its fields and groups, flattened groups' fields included.
class KeyCollector {
 public:
  template <typename T>
  void field(T&, const Spec& spec) {
    keys.push_back(spec.name);
  }
  template <typename S>
  void group(S&, const Spec& spec) {
    keys.push_back(spec.name);
  }
  template <typename S>
  void flatten(S& sub) {
    sub.describe(*this);
  }
  std::vector<std::string_view> keys;
};

template <typename S>
std::vector<std::string_view> keys_of(const S& p) {
  KeyCollector k;
  const_cast<S&>(p).describe(k);
  return k.keys;
}

/// A visitor that passes on only the field named `name` (a section that holds one field of
/// another struct, such as a scenario's `planner.ratios`).
template <typename Inner>
class Only {
 public:
  Only(std::string_view name, Inner& inner) : name_(name), inner_(inner) {}
  template <typename T>
  void field(T& value, const Spec& spec) {
    if (spec.name == name_) inner_.field(value, spec);
  }
  template <typename S>
  void group(S& sub, const Spec& spec) {
    if (spec.name == name_) inner_.group(sub, spec);
  }
  template <typename S>
  void flatten(S& sub) {
    sub.describe(*this);
  }

 private:
  std::string_view name_;
  Inner& inner_;
};

}  // namespace ctp::params
