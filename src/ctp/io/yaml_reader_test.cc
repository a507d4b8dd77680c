#include "ctp/io/yaml_reader.h"

#include <gtest/gtest.h>

#include "ctp/common/error.h"
#include "ctp/common/text_file.h"
#include "ctp/common/testing/error_message.h"

namespace ctp::io {
namespace {

std::string error_of(const std::function<void()>& f) { return ctp::testing::error_message(f); }

TEST(YamlValue, UnknownFieldNamesFileLineAndSuggestion) {
  const auto v = YamlValue::load_string("a: 1\nlane_widht_m: 3\n", "x.yaml");
  const std::string e = error_of([&] { v.expect_map({"a", "lane_width_m"}); });
  EXPECT_NE(e.find("x.yaml:2:1: lane_widht_m: unknown field"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'lane_width_m'?"), std::string::npos) << e;
}

// A field given twice would otherwise keep one value and drop the other without a word; a key
// that is a list or map is no field name (it used to escape as a yaml-cpp conversion error).
TEST(YamlValue, DuplicateAndNonScalarKeysAreErrors) {
  const auto twice = YamlValue::load_string("ego: {distance_m: 20.0, speed_mps: 6.0, distance_m: 5}\n", "d.yaml");
  const std::string e = error_of([&] { twice.at("ego").expect_map({"distance_m", "speed_mps"}); });
  EXPECT_NE(e.find("d.yaml:1:"), std::string::npos) << e;
  EXPECT_NE(e.find("ego.distance_m: field given twice"), std::string::npos) << e;
  const auto complex = YamlValue::load_string("? [a, b]\n: 1\n", "c.yaml");
  const std::string c = error_of([&] { complex.expect_map({"a"}); });
  EXPECT_NE(c.find("c.yaml:1:"), std::string::npos) << c;
  EXPECT_NE(c.find("expected a field name"), std::string::npos) << c;
  EXPECT_EQ(error_of([] { YamlValue::load_string("a: 1\nb: 2\n", "ok.yaml").expect_map({"a", "b"}); }), "(no error)");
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

// Seeds: the sweep's episode seeds use 63 bits, so a scenario file must take any 64-bit value back,
// and nothing else (a sign, a fraction, an overflow would otherwise wrap or truncate).
TEST(YamlValue, SeedsTakeEvery64BitValueAndNothingElse) {
  const auto v = YamlValue::load_string("a: 18446744073709551615\nb: 9223372036854775807\nc: 0\n", "s.yaml");
  EXPECT_EQ(v.get_uint64("a", 1), 18446744073709551615ULL);
  EXPECT_EQ(v.get_uint64("b", 1), 9223372036854775807ULL);
  EXPECT_EQ(v.get_uint64("c", 1), 0U);
  EXPECT_EQ(v.get_uint64("absent", 7), 7U);
  for (const char* bad : {"-1", "+1", "1.5", "1e3", "18446744073709551616", "0x10", "seven", "''", "[1]"}) {
    const auto w = YamlValue::load_string(std::string("seed: ") + bad + "\n", "s.yaml");
    const std::string e = error_of([&] { (void)w.get_uint64("seed", 1); });
    EXPECT_NE(e.find("s.yaml:1:7: seed: expected a non-negative integer"), std::string::npos) << bad << ": " << e;
  }
}

// Integers are decimal: yaml-cpp alone takes 0x10 and reads 010 as octal 8.
TEST(YamlValue, IntegersAreDecimalAndInRange) {
  const auto v = YamlValue::load_string("a: 010\nb: -7\nc: 2147483647\n", "i.yaml");
  EXPECT_EQ(v.get("a", 0), 10);
  EXPECT_EQ(v.get("b", 0), -7);
  EXPECT_EQ(v.get("c", 0), 2147483647);
  for (const char* bad : {"0x10", "+1", "1.5", "2147483648", "1e3", "ten", "''"}) {
    const auto w = YamlValue::load_string(std::string("n: ") + bad + "\n", "i.yaml");
    const std::string e = error_of([&] { (void)w.get("n", 1); });
    EXPECT_NE(e.find("i.yaml:1:4: n: expected an integer"), std::string::npos) << bad << ": " << e;
  }
}

TEST(YamlValue, SyntaxErrorHasALine) {
  const std::string e = error_of([] { (void)YamlValue::load_string("a: [1, 2\nb: 3\n", "bad.yaml"); });
  EXPECT_NE(e.find("bad.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find("invalid YAML"), std::string::npos) << e;
  EXPECT_NE(error_of([] { (void)YamlValue::load_file("/nonexistent/x.yaml"); }).find("cannot open"), std::string::npos);
  // A directory is no file (it read as an empty document, every field at its default).
  EXPECT_NE(error_of([] { (void)YamlValue::load_file("/tmp"); }).find("/tmp: is a directory; expected a YAML file"), std::string::npos);
}

// Refused before the tree is built, at the line where the limit is passed: nesting (flow or
// block), the number of values, bytes that are not UTF-8, NUL bytes, and the size.
TEST(YamlValue, LimitsAndEncodingAreCheckedFirstWithTheirLine) {
  const std::string deep = "a: 1\nb: " + std::string(100000, '[') + std::string(100000, ']') + "\n";
  EXPECT_EQ(error_of([&] { (void)YamlValue::load_string(deep, "d.yaml"); }),
            "d.yaml:2:67: lists or maps nested deeper than 64 levels; expected a shallower file (docs/scenarios.md, \"Limits\")");
  std::string block = "a:\n";
  for (int i = 0; i < 70; ++i) block += std::string(2 * i + 2, ' ') + "- k:\n";
  EXPECT_NE(error_of([&] { (void)YamlValue::load_string(block, "b.yaml"); }).find("nested deeper than 64 levels"), std::string::npos);
  std::string ok_depth = std::string(kMaxYamlDepth, '[') + std::string(kMaxYamlDepth, ']');
  EXPECT_EQ(error_of([&] { (void)YamlValue::load_string(ok_depth, "o.yaml"); }), "(no error)");
  std::string many = "x: [";
  for (std::size_t i = 0; i < kMaxYamlNodes; ++i) many += "1,";
  many += "1]\n";
  EXPECT_EQ(error_of([&] { (void)YamlValue::load_string(many, "m.yaml"); }).rfind("m.yaml:1:", 0), 0U);
  EXPECT_NE(error_of([&] { (void)YamlValue::load_string(many, "m.yaml"); }).find("more than 100000 values"), std::string::npos);
  EXPECT_EQ(error_of([&] { (void)YamlValue::load_string("name: ok\nb: caf\xE9\n", "u.yaml"); }),
            "u.yaml:2:7: byte 0xE9: expected UTF-8 text (a YAML file)");
  EXPECT_EQ(error_of([&] { (void)YamlValue::load_string("a: \xED\xA0\x80\n", "s.yaml"); }).rfind("s.yaml:1:4: byte 0xED", 0), 0U);  // a surrogate
  EXPECT_EQ(error_of([&] { (void)YamlValue::load_string(std::string("a: 1\n\0b: 2\n", 11), "n.yaml"); }),
            "n.yaml:2:1: byte 0x00 (NUL): expected UTF-8 text (a YAML file)");
  EXPECT_EQ(error_of([&] { (void)YamlValue::load_string("name: \"caf\xC3\xA9 \xE2\x86\x92\"\n", "g.yaml"); }), "(no error)");
  EXPECT_NE(error_of([&] { (void)YamlValue::load_string(std::string(kMaxYamlBytes + 1, ' '), "l.yaml"); }).find("larger than 1 MiB"), std::string::npos);
}

// yaml-cpp reports endless documents for some malformed text (a lone ","; found by the fuzzer, it
// took 100,000 events to refuse): only the first document is read and counted.
TEST(YamlValue, OnlyTheFirstDocumentIsCounted) {
  for (const char* text : {",", ",\n,", "a: 1\n---\nb: 2\n"}) {
    EXPECT_EQ(error_of([&] { (void)YamlValue::load_string(text, "c.yaml"); }).find("more than"), std::string::npos) << text;
  }
}

TEST(EditDistance, Basics) {
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3U);
  EXPECT_EQ(edit_distance("", "abc"), 3U);
  EXPECT_EQ(edit_distance("same", "same"), 0U);
}

}  // namespace
}  // namespace ctp::io
