#pragma once
/// Reading JSON files strictly (ctp solve --json reports): a key given twice in one object is
/// refused (nlohmann's parser would keep the last one without a word), and so is nesting deeper
/// than a bound, before the document is used.

#include <nlohmann/json.hpp>

#include <cstddef>
#include <set>
#include <string>
#include <vector>

#include "ctp/common/error.h"

namespace ctp {

/// Nesting of JSON arrays and objects within each other that parse_json_strict accepts.
inline constexpr std::size_t kMaxJsonDepth = 64;

/// The JSON document `text` of file `name`; throws InvalidInputError naming the file (and the key)
/// for malformed JSON, a key given twice in one object or nesting deeper than kMaxJsonDepth.
inline nlohmann::json parse_json_strict(const std::string& text, const std::string& name) {
  std::vector<std::set<std::string>> keys;  // the keys seen in each open object
  const nlohmann::json::parser_callback_t check = [&](int depth, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
    using E = nlohmann::json::parse_event_t;
    if ((event == E::object_start || event == E::array_start) && static_cast<std::size_t>(depth) >= kMaxJsonDepth) {
      throw InvalidInputError(name + ": arrays or objects nested deeper than " + std::to_string(kMaxJsonDepth) + " levels; expected a ctp report");
    }
    if (event == E::object_start) keys.emplace_back();
    if (event == E::object_end && !keys.empty()) keys.pop_back();
    if (event == E::key && !keys.empty() && parsed.is_string() && !keys.back().insert(parsed.get<std::string>()).second) {
      throw InvalidInputError(name + ": key \"" + parsed.get<std::string>() + "\" given twice in one object; expected each key once");
    }
    return true;
  };
  try {
    return nlohmann::json::parse(text, check);
  } catch (const nlohmann::json::exception& e) {
    throw InvalidInputError(name + ": not valid JSON (" + e.what() + ")");
  }
}

}  // namespace ctp
