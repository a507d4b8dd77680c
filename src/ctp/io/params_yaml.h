#pragma once
/// Reading declared parameters (common/params.h) from a YAML section: the section's keys are the
/// declaration's (an unknown key is an error naming the accepted ones), each present field is
/// read as its declared type, and validation errors (ranges, list sizes, relations) are reported
/// at the file, line and column of the field they name.

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "ctp/common/params.h"
#include "ctp/io/yaml_reader.h"

namespace ctp::io {

/// Where each field read came from, by its path, for reporting validation errors at its line.
class FieldLocations {
 public:
  void record(const YamlValue& v) { at_.insert_or_assign(v.path(), v); }
  /// The node of `field` or of its nearest recorded parent (`a.b[2].c` -> `a.b[2]` -> `a.b` -> `a`).
  const YamlValue* find(std::string field) const;
  /// Rethrows a FieldError as InvalidInputError "file:line:col: <message>" at its field's node
  /// (else at `fallback`'s).
  [[noreturn]] void fail(const FieldError& e, const YamlValue& fallback) const;

 private:
  std::map<std::string, YamlValue, std::less<>> at_;
};

/// Reads the fields of one section into a declared struct; fields not given keep their values.
class YamlParamReader {
 public:
  YamlParamReader(const YamlValue& node, FieldLocations& where) : node_(node), where_(where) {}

  template <typename T>
  void field(T& value, const params::Spec& spec) {
    if (auto c = node_.find(spec.name)) {
      where_.record(*c);
      read(*c, value, spec);
      // Each entry of a list where it stands, for messages about one of them.
      if constexpr (params::is_vector<T>::value) {
        for (std::size_t i = 0; i < c->size(); ++i) where_.record((*c)[i]);
      }
    }
  }
  template <typename S>
  void group(S& sub, const params::Spec& spec) {
    if (auto c = node_.find(spec.name)) {
      where_.record(*c);
      read_section(*c, sub, where_);
    }
  }
  template <typename S>
  void flatten(S& sub) {
    sub.describe(*this);
  }

  /// Checks the section's keys (`extra`: keys its caller reads itself), then reads its fields.
  template <typename S>
  static void read_section(const YamlValue& node, S& p, FieldLocations& where, std::vector<std::string_view> extra = {}) {
    std::vector<std::string_view> keys = params::keys_of(p);
    keys.insert(keys.end(), extra.begin(), extra.end());
    node.expect_map(keys);
    YamlParamReader r(node, where);
    p.describe(r);
  }

 private:
  template <typename T>
  static void read(const YamlValue& v, T& out, const params::Spec& spec) {
    if constexpr (std::same_as<T, bool>) {
      out = v.as_bool();
    } else if constexpr (std::floating_point<T>) {
      out = static_cast<T>(v.as_double());
    } else if constexpr (std::signed_integral<T>) {
      out = static_cast<T>(v.as_int());
    } else if constexpr (std::unsigned_integral<T>) {
      const std::uint64_t x = v.as_uint64();
      if (x > std::numeric_limits<T>::max()) v.fail(params::value_text(x) + ": expected at most " + params::value_text(std::numeric_limits<T>::max()));
      out = static_cast<T>(x);
    } else if constexpr (std::same_as<T, std::string>) {
      out = v.as_string();
      if (!params::is_utf8(out)) v.fail("expected UTF-8 text");
    } else if constexpr (params::Named<T>) {
      const std::string t = v.as_string();
      const auto e = find_named<T>(t);
      if (!e) v.fail("'" + t + "'; expected " + choices_of<T>());
      out = *e;
    } else if constexpr (params::is_optional<T>::value) {
      typename T::value_type x{};
      read(v, x, spec);
      out = x;
    } else if constexpr (params::is_vector<T>::value) {
      read_list(v, out, spec);
    } else {
      static_assert(sizeof(T) == 0, "a declared field of a type the YAML reader does not know");
    }
  }

  template <typename T>
  static void read_list(const YamlValue& v, std::vector<T>& out, const params::Spec& spec) {
    if (!v.is_sequence()) v.fail("expected a list");
    // Bounded before anything is allocated: a list of millions is a mistake, not a wish.
    if (spec.max_items > 0 && v.size() > spec.max_items) {
      v.fail(std::to_string(v.size()) + " entries: expected at most " + std::to_string(spec.max_items));
    }
    out.clear();
    out.reserve(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) {
      T x{};
      read(v[i], x, spec);
      out.push_back(x);
    }
  }

  const YamlValue& node_;
  FieldLocations& where_;
};

/// Reads section `node` into `p` and validates it (p.validate(node's path)); every error names the
/// file, line and field.
template <typename S>
void read_params(const YamlValue& node, S& p, std::vector<std::string_view> extra_keys = {}) {
  FieldLocations where;
  YamlParamReader::read_section(node, p, where, std::move(extra_keys));
  try {
    p.validate(node.path());
  } catch (const FieldError& e) {
    where.fail(e, node);
  }
}

}  // namespace ctp::io
