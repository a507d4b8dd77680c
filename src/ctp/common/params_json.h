#pragma once
/// Declared parameters (common/params.h) as JSON, as every run writes them beside its results:
/// groups as nested objects, enums by name, an unset optional as null.

#include <nlohmann/json.hpp>

#include "ctp/common/params.h"

namespace ctp::params {

class JsonParamWriter {
 public:
  explicit JsonParamWriter(nlohmann::json& out) : out_(out) {}

  template <typename T>
  void field(const T& value, const Spec& spec) {
    out_[std::string(spec.name)] = to_value(value);
  }
  template <typename S>
  void group(S& sub, const Spec& spec) {
    nlohmann::json& j = out_[std::string(spec.name)];
    j = nlohmann::json::object();
    JsonParamWriter w(j);
    sub.describe(w);
  }
  template <typename S>
  void flatten(S& sub) {
    sub.describe(*this);
  }

  template <typename T>
  static nlohmann::json to_value(const T& v) {
    if constexpr (Named<T>) {
      return std::string(name_of(v));
    } else if constexpr (is_optional<T>::value) {
      return v ? to_value(*v) : nlohmann::json(nullptr);
    } else if constexpr (is_vector<T>::value) {
      nlohmann::json a = nlohmann::json::array();
      for (const auto& x : v) a.push_back(to_value(x));
      return a;
    } else {
      return v;
    }
  }

 private:
  nlohmann::json& out_;
};

/// Every declared field of `p` as a JSON object.
template <typename S>
nlohmann::json params_json(const S& p) {
  nlohmann::json j = nlohmann::json::object();
  JsonParamWriter w(j);
  const_cast<S&>(p).describe(w);  // describe() only reads through a writer
  return j;
}

}  // namespace ctp::params
