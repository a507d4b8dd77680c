#include "ctp/common/params.h"

#include <gtest/gtest.h>

#include "ctp/common/params_doc.h"
#include "ctp/common/params_json.h"

namespace ctp::params {
namespace {

enum class Colour { red, green };
inline constexpr NamedValue<Colour> kColourNames[] = {{Colour::red, "red"}, {Colour::green, "green"}};
constexpr std::span<const NamedValue<Colour>> enum_names(Colour) { return kColourNames; }

struct Inner {
  double gain = 2.0;
  template <typename V>
  void describe(V& v) {
    v.field(gain, {.name = "gain", .doc = "a gain", .range = above_to(0.0, 10.0)});
  }
};

struct Extra {
  int count = 3;
  template <typename V>
  void describe(V& v) {
    v.field(count, {.name = "extra_count", .doc = "a count", .range = between(0, 5)});
  }
};

struct Example {
  double speed_mps = 1.5;
  bool on = true;
  Colour colour = Colour::green;
  std::optional<double> limit_m;
  std::vector<double> list{0.1, 0.2};
  std::string label = "x";
  Inner inner;
  Extra extra;
  template <typename V>
  void describe(V& v) {
    v.field(speed_mps, {.name = "speed_mps", .unit = "m/s", .doc = "a speed", .range = between(0.0, 20.0)});
    v.field(on, {.name = "on", .doc = "a switch"});
    v.field(colour, {.name = "colour", .doc = "a colour"});
    v.field(limit_m, {.name = "limit_m", .unit = "m", .doc = "a limit", .range = at_least(1.0), .unset = "none"});
    v.field(list, {.name = "list", .doc = "ratios", .range = from_below(0.0, 1.0), .min_items = 1, .max_items = 3});
    v.field(label, {.name = "label", .doc = "a name"});
    v.group(inner, {.name = "inner", .doc = "nested"});
    v.flatten(extra);
  }
  void check_relations(const std::string& where) const {
    if (on && colour == Colour::red) throw FieldError(where + ".colour", "red", "not while on");
  }
  void validate(const std::string& where = "ex") const { params::validate(*this, where); }
};

std::string field_of(const Example& e) {
  try {
    e.validate();
  } catch (const FieldError& err) {
    return err.field() + " | " + err.what();
  }
  return "";
}

TEST(Params, DefaultsAreValidAndEachViolationNamesItsField) {
  Example e;
  EXPECT_EQ(field_of(e), "");
  e.speed_mps = 25.0;
  EXPECT_EQ(field_of(e), "ex.speed_mps | ex.speed_mps = 25: expected 0 to 20 m/s");
  e = {};
  e.limit_m = 0.5;
  EXPECT_EQ(field_of(e), "ex.limit_m | ex.limit_m = 0.5: expected >= 1 m");
  e = {};
  e.list = {0.1, 1.0};
  EXPECT_EQ(field_of(e), "ex.list[1] | ex.list[1] = 1: expected in [0, 1)");
  e.list = {};
  EXPECT_EQ(field_of(e), "ex.list | ex.list = 0 entries: expected 1 to 3 entries");
  e = {};
  e.inner.gain = 0.0;
  EXPECT_EQ(field_of(e), "ex.inner.gain | ex.inner.gain = 0: expected in (0, 10]");
  e = {};
  e.extra.count = 9;  // flattened: named at the struct's own level
  EXPECT_EQ(field_of(e), "ex.extra_count | ex.extra_count = 9: expected 0 to 5");
  e = {};
  e.colour = Colour::red;  // a relation, checked after the ranges
  EXPECT_EQ(field_of(e), "ex.colour | ex.colour = red: not while on");
  e = {};
  e.label = "\xff";
  EXPECT_EQ(field_of(e), "ex.label | ex.label: expected UTF-8 text");
  e = {};
  e.speed_mps = std::nan("");
  EXPECT_NE(field_of(e), "");
}

TEST(Params, KeysAreTheFieldsGroupsAndFlattenedFields) {
  const std::vector<std::string_view> keys = keys_of(Example{});
  const std::vector<std::string_view> expected{"speed_mps", "on", "colour", "limit_m", "list", "label", "inner", "extra_count"};
  EXPECT_EQ(keys, expected);
}

TEST(Params, JsonHasEveryFieldByName) {
  Example e;
  const nlohmann::json j = params_json(e);
  EXPECT_EQ(j.at("speed_mps"), 1.5);
  EXPECT_EQ(j.at("colour"), "green");
  EXPECT_TRUE(j.at("limit_m").is_null());
  EXPECT_EQ(j.at("list").size(), 2U);
  EXPECT_EQ(j.at("inner").at("gain"), 2.0);
  EXPECT_EQ(j.at("extra_count"), 3);
  EXPECT_EQ(j.size(), keys_of(e).size());
}

TEST(Params, TheReferenceTableHasARowPerField) {
  const std::string t = markdown_table(Example{}, "ex");
  EXPECT_NE(t.find("| `ex.speed_mps` | m/s | 1.5 | 0 to 20 | a speed |"), std::string::npos) << t;
  EXPECT_NE(t.find("| `ex.colour` |  | green | red or green | a colour |"), std::string::npos) << t;
  EXPECT_NE(t.find("| `ex.limit_m` | m | unset | >= 1; unset: none | a limit |"), std::string::npos) << t;
  EXPECT_NE(t.find("| `ex.inner.gain` |"), std::string::npos) << t;
  EXPECT_EQ(std::count(t.begin(), t.end(), '\n'), 2 + 8);  // header, rule, eight fields
}

TEST(Params, RangesDescribeThemselves) {
  EXPECT_EQ(describe_range(between(0.01, 5.0), "s"), "0.01 to 5 s");
  EXPECT_EQ(describe_range(above(0.0), ""), "> 0");
  EXPECT_EQ(describe_range(at_least(2.0), "m"), ">= 2 m");
  EXPECT_TRUE(between(1, 2).contains(1.0));
  EXPECT_FALSE(above(1).contains(1.0));
  EXPECT_FALSE(from_below(0, 1).contains(1.0));
  EXPECT_FALSE(between(0, 1).contains(std::nan("")));
  EXPECT_TRUE(is_utf8("h\xc3\xa9llo"));
  EXPECT_FALSE(is_utf8("\xc3"));
  EXPECT_FALSE(is_utf8("\x80"));
}

}  // namespace
}  // namespace ctp::params
