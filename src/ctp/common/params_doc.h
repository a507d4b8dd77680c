#pragma once
/// The reference table of declared parameters (common/params.h), as docs/scenarios.md prints it:
/// one row per field with its key (nested groups as `model.step_s`), unit, default, allowed values
/// and meaning, from a default-constructed struct.

#include <string>

#include "ctp/common/params.h"

namespace ctp::params {

class MarkdownTable {
 public:
  explicit MarkdownTable(std::string prefix = "") : prefix_(std::move(prefix)) {}

  template <typename T>
  void field(const T& value, const Spec& spec) {
    rows_ += "| `" + join_path(prefix_, spec.name) + "` | " + std::string(spec.unit.empty() ? "" : spec.unit) + " | " +
             default_text(value, spec) + " | " + allowed_text<T>(spec) + " | " + std::string(spec.doc) + " |\n";
  }
  template <typename S>
  void group(S& sub, const Spec& spec) {
    MarkdownTable t(join_path(prefix_, spec.name));
    sub.describe(t);
    rows_ += t.rows_;
  }
  template <typename S>
  void flatten(S& sub) {
    sub.describe(*this);
  }

  static std::string header() { return "| field | unit | default | allowed | meaning |\n|---|---|---|---|---|\n"; }
  const std::string& rows() const { return rows_; }

 private:
  template <typename T>
  static std::string default_text(const T& v, const Spec& spec) {
    if constexpr (is_optional<T>::value) {
      return v ? default_text(*v, spec) : "unset";
    } else if constexpr (is_vector<T>::value) {
      std::string s = "[";
      for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + default_text(v[i], spec);
      return s + "]";
    } else if constexpr (std::same_as<T, std::string>) {
      return v.empty() ? "\"\"" : v;
    } else {
      return value_text(v);
    }
  }

  template <typename T>
  static std::string allowed_text(const Spec& spec) {
    if constexpr (is_optional<T>::value) {
      std::string a = allowed_text<typename T::value_type>(spec);
      return spec.unset.empty() ? a : a + "; unset: " + std::string(spec.unset);
    } else if constexpr (is_vector<T>::value) {
      std::string n = spec.max_items ? std::to_string(spec.min_items) + " to " + std::to_string(spec.max_items)
                                     : "at least " + std::to_string(spec.min_items);
      return "a list of " + n + ", each " + allowed_text<typename T::value_type>(spec);
    } else if constexpr (std::same_as<T, bool>) {
      return "true or false";
    } else if constexpr (Named<T>) {
      return choices_of<T>();
    } else if constexpr (Number<T>) {
      return describe_range(spec.range, "");
    } else {
      return "text";
    }
  }

  std::string prefix_;
  std::string rows_;
};

/// The whole table of `p`'s fields (header included), keys prefixed by `prefix`.
template <typename S>
std::string markdown_table(const S& p, const std::string& prefix = "") {
  MarkdownTable t(prefix);
  const_cast<S&>(p).describe(t);
  return MarkdownTable::header() + t.rows();
}

}  // namespace ctp::params
