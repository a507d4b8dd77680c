#pragma once
/// Strict reading of YAML configuration files: every value is looked up by name with its unit in
/// the name, unknown or misspelt fields are errors, and every error names the file, the line and
/// column, the field and what was expected.

#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace ctp::io {

/// Limits of a YAML file (docs/scenarios.md, "Limits"), besides its size (common/text_file.h's
/// kMaxYamlBytes): values (scalars, lists and maps, of the first document, the one read) and nesting.
inline constexpr std::size_t kMaxYamlNodes = 100000;
inline constexpr std::size_t kMaxYamlDepth = 64;

/// A YAML node with the file it came from and its field path (e.g. `arms.north.lane_width_m`).
class YamlValue {
 public:
  /// Parses a file; throws InvalidInputError on a missing file or a syntax error (with its line).
  static YamlValue load_file(const std::string& path);
  /// Parses text (for tests and inline documents); `name` stands for the file in messages. Text
  /// that is not UTF-8, holds a NUL byte or passes a limit above is refused before it is parsed.
  static YamlValue load_string(const std::string& text, const std::string& name);

  YamlValue(YAML::Node node, std::string file, std::string path);

  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  const YAML::Node& node() const { return node_; }
  bool is_map() const { return node_.IsMap(); }
  bool is_sequence() const { return node_.IsSequence(); }
  bool is_null() const { return !node_ || node_.IsNull(); }
  std::size_t size() const { return node_.size(); }

  /// "file:line:col: field": the place to name in a message.
  std::string where() const;
  /// "file:line:col" (just "file" for a node without a position).
  std::string location() const;
  /// Throws InvalidInputError "where: what".
  [[noreturn]] void fail(const std::string& what) const;

  /// Requires a map whose keys are all in `allowed`; an unknown key is an error naming the
  /// accepted keys (and the closest one, for a misspelling).
  void expect_map(std::initializer_list<std::string_view> allowed) const;
  void expect_map(std::span<const std::string_view> allowed) const;
  bool has(std::string_view key) const;
  /// A child that must exist.
  YamlValue at(std::string_view key) const;
  /// A child that may be absent.
  std::optional<YamlValue> find(std::string_view key) const;
  /// Elements of a sequence.
  YamlValue operator[](std::size_t i) const;

  double as_double() const;
  int as_int() const;
  /// A non-negative integer up to 2^64 - 1 in decimal digits (a seed: the sweep's episode seeds
  /// use all 63 bits, and a scenario file must take any of them back).
  std::uint64_t as_uint64() const;
  bool as_bool() const;
  std::string as_string() const;
  std::vector<double> as_doubles() const;

  double get(std::string_view key, double fallback) const;
  int get(std::string_view key, int fallback) const;
  std::uint64_t get_uint64(std::string_view key, std::uint64_t fallback) const;
  bool get(std::string_view key, bool fallback) const;
  std::string get(std::string_view key, const char* fallback) const;

 private:
  YAML::Node node_;
  std::string file_;
  std::string path_;
};

/// Levenshtein distance, for "did you mean" hints.
std::size_t edit_distance(std::string_view a, std::string_view b);

}  // namespace ctp::io
