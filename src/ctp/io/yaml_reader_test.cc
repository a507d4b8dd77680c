#include "ctp/io/yaml_reader.h"

#include <gtest/gtest.h>

#include "ctp/common/error.h"

namespace ctp::io {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InvalidInputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(YamlValue, UnknownFieldNamesFileLineAndSuggestion) {
  const auto v = YamlValue::load_string("a: 1\nlane_widht_m: 3\n", "x.yaml");
  const std::string e = error_of([&] { v.expect_map({"a", "lane_width_m"}); });
  EXPECT_NE(e.find("x.yaml:2:1: lane_widht_m: unknown field"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'lane_width_m'?"), std::string::npos) << e;
}

TEST(YamlValue, WrongTypesNameTheField) {
  const auto v = YamlValue::load_string("outer:\n  width_m: wide\n  n: 2.5\n  list: [1, x]\n", "f.yaml");
  EXPECT_NE(error_of([&] { (void)v.at("outer").get("width_m", 1.0); }).find("f.yaml:2:12: outer.width_m: expected a number, got 'wide'"),
            std::string::npos);
  EXPECT_NE(error_of([&] { (void)v.at("outer").get("n", 1); }).find("outer.n: expected an integer"), std::string::npos);
  EXPECT_NE(error_of([&] { (void)v.at("outer").at("list").as_doubles(); }).find("outer.list[1]: expected a number"),
            std::string::npos);
  EXPECT_NE(error_of([&] { (void)v.at("missing"); }).find("missing required field 'missing'"), std::string::npos);
}

TEST(YamlValue, SyntaxErrorHasALine) {
  const std::string e = error_of([] { (void)YamlValue::load_string("a: [1, 2\nb: 3\n", "bad.yaml"); });
  EXPECT_NE(e.find("bad.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find("invalid YAML"), std::string::npos) << e;
  EXPECT_NE(error_of([] { (void)YamlValue::load_file("/nonexistent/x.yaml"); }).find("cannot open"), std::string::npos);
}

TEST(EditDistance, Basics) {
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3U);
  EXPECT_EQ(edit_distance("", "abc"), 3U);
  EXPECT_EQ(edit_distance("same", "same"), 0U);
}

}  // namespace
}  // namespace ctp::io
