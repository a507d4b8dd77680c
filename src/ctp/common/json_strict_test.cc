// parse_json_strict: a key given twice, nesting past the bound and malformed JSON are errors
// naming the file; anything else parses as nlohmann would.

#include "ctp/common/json_strict.h"
#include "ctp/common/testing/error_message.h"

#include <gtest/gtest.h>

#include <string>

namespace ctp {
namespace {

std::string error_of(const std::string& text) {
  return testing::error_message([&] { return parse_json_strict(text, "r.json"); });
}

TEST(JsonStrict, RefusesAKeyGivenTwiceInOneObject) {
  EXPECT_EQ(error_of(R"({"a": 1, "a": 2})"), "r.json: key \"a\" given twice in one object; expected each key once");
  EXPECT_EQ(error_of(R"({"o": {"x": 1, "y": {"x": 2}, "x": 3}})"), "r.json: key \"x\" given twice in one object; expected each key once");
  // The same key in two objects, or twice in a list of objects, is no duplicate.
  EXPECT_EQ(error_of(R"({"a": {"x": 1}, "b": {"x": 1}, "c": [{"x": 1}, {"x": 2}]})"), "(no error)");
  EXPECT_EQ(parse_json_strict(R"({"a": [1, 2], "b": {"c": "d"}})", "r.json"), nlohmann::json::parse(R"({"a": [1, 2], "b": {"c": "d"}})"));
}

TEST(JsonStrict, BoundsNestingAndNamesTheFileOfMalformedJson) {
  EXPECT_EQ(error_of(std::string(kMaxJsonDepth, '[') + std::string(kMaxJsonDepth, ']')), "(no error)");
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  EXPECT_EQ(error_of(deep), "r.json: arrays or objects nested deeper than 64 levels; expected a ctp report");
  EXPECT_EQ(error_of(std::string(kMaxJsonDepth + 1, '{')).find("r.json: "), 0U);
  for (const char* bad : {"", "{", "{\"a\": }", "[1, 2", "nul", "{\"a\": 1} x"}) {
    EXPECT_EQ(error_of(bad).rfind("r.json: not valid JSON (", 0), 0U) << bad << ": " << error_of(bad);
  }
}

}  // namespace
}  // namespace ctp
