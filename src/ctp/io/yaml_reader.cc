#include "ctp/io/yaml_reader.h"

#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "ctp/common/error.h"
#include "ctp/common/text_file.h"

namespace ctp::io {

namespace {

/// "name:line:col" (appended piece by piece: GCC 12 warns falsely, -Wrestrict, on ":" + std::to_string).
std::string at_mark(const std::string& name, const YAML::Mark& m) {
  std::string out = name;
  out += ':';
  out += std::to_string(m.line + 1);
  out += ':';
  out += std::to_string(m.column + 1);
  return out;
}

/// The offset of the first byte of `s` that does not belong to a well-formed UTF-8 sequence
/// (overlong forms, surrogates and code points past U+10FFFF included), or npos.
std::size_t first_non_utf8(std::string_view s) {
  const auto* b = reinterpret_cast<const unsigned char*>(s.data());
  for (std::size_t i = 0; i < s.size();) {
    const unsigned c = b[i];
    if (c < 0x80) {
      ++i;
      continue;
    }
    const std::size_t n = c >= 0xC2 && c <= 0xDF ? 2 : c >= 0xE0 && c <= 0xEF ? 3 : c >= 0xF0 && c <= 0xF4 ? 4 : 0;
    if (n == 0 || i + n > s.size()) return i;
    std::uint32_t cp = c & (n == 2 ? 0x1Fu : n == 3 ? 0x0Fu : 0x07u);
    for (std::size_t k = 1; k < n; ++k) {
      if ((b[i + k] & 0xC0u) != 0x80u) return i;
      cp = (cp << 6) | (b[i + k] & 0x3Fu);
    }
    if ((n == 3 && (cp < 0x800 || (cp >= 0xD800 && cp <= 0xDFFF))) || (n == 4 && (cp < 0x10000 || cp > 0x10FFFF))) return i;
    i += n;
  }
  return std::string_view::npos;
}

/// Text checks before any parsing: UTF-8 throughout (names end up in JSON and CSV files), no NUL.
void check_text(const std::string& text, const std::string& name) {
  const std::size_t nul = text.find('\0');
  const std::size_t bad = std::min(nul, first_non_utf8(text));
  if (bad == std::string::npos) return;
  const std::size_t line_start = bad == 0 ? 0 : text.rfind('\n', bad - 1) + 1;  // npos + 1 == 0
  YAML::Mark m;
  m.line = static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(bad), '\n'));
  m.column = static_cast<int>(bad - line_start);
  char hex[8];
  std::snprintf(hex, sizeof hex, "0x%02X", static_cast<unsigned char>(text[bad]));
  throw InvalidInputError(at_mark(name, m) + ": byte " + hex + (bad == nul ? " (NUL)" : "") +
                          ": expected UTF-8 text (a YAML file)");
}

/// Counts nesting and nodes as the parser reports them, and stops it (an error at the node's
/// line) past the limits, before yaml-cpp builds a tree of them: a file of a million list entries
/// or lists nested 100,000 deep is refused at once.
class LimitCounter : public YAML::EventHandler {
 public:
  explicit LimitCounter(const std::string& name) : name_(name) {}
  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& m, YAML::anchor_t) override { node(m); }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { node(m); }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t, const std::string&) override { node(m); }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override { open(m); }
  void OnSequenceEnd() override { --depth_; }
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override { open(m); }
  void OnMapEnd() override { --depth_; }

 private:
  void node(const YAML::Mark& m) {
    if (++nodes_ > kMaxYamlNodes) {
      throw InvalidInputError(at_mark(name_, m) + ": more than " + std::to_string(kMaxYamlNodes) +
                              " values; expected a smaller file (docs/scenarios.md, \"Limits\")");
    }
  }
  void open(const YAML::Mark& m) {
    node(m);
    if (++depth_ > kMaxYamlDepth) {
      throw InvalidInputError(at_mark(name_, m) + ": lists or maps nested deeper than " + std::to_string(kMaxYamlDepth) +
                              " levels; expected a shallower file (docs/scenarios.md, \"Limits\")");
    }
  }
  const std::string& name_;
  std::size_t nodes_ = 0;
  std::size_t depth_ = 0;
};

[[noreturn]] void fail_yaml(const YAML::Exception& e, const std::string& name) {
  throw InvalidInputError(at_mark(name, e.mark) + ": invalid YAML: " + e.msg);
}

}  // namespace

YamlValue YamlValue::load_file(const std::string& path) {
  return load_string(read_text_file(path, "a YAML file", kMaxYamlBytes), path);
}

YamlValue YamlValue::load_string(const std::string& text, const std::string& name) {
  if (text.size() > kMaxYamlBytes) {
    throw InvalidInputError(name + ": " + std::to_string(text.size()) + " bytes, larger than " + size_text(kMaxYamlBytes) + ", the limit for a YAML file");
  }
  check_text(text, name);
  try {
    // First the events alone (bounded), then the tree: a document too large or too deep is refused
    // before any of it is built. Only the first document, the one YAML::Load reads (yaml-cpp
    // reports documents without end for some malformed text, such as a lone ",").
    std::istringstream in(text);
    YAML::Parser parser(in);
    LimitCounter counter(name);
    parser.HandleNextDocument(counter);
    return {YAML::Load(text), name, ""};
  } catch (const YAML::Exception& e) {
    fail_yaml(e, name);
  }
}

YamlValue::YamlValue(YAML::Node node, std::string file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {}

std::string YamlValue::location() const {
  return node_ && node_.Mark().line >= 0 ? at_mark(file_, node_.Mark()) : file_;
}

std::string YamlValue::where() const {
  std::string out = location();
  out += ": ";
  out += path_.empty() ? "(document)" : path_;
  return out;
}

void YamlValue::fail(const std::string& what) const { throw InvalidInputError(where() + ": " + what); }

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

void YamlValue::expect_map(std::initializer_list<std::string_view> allowed) const {
  expect_map(std::span<const std::string_view>(allowed.begin(), allowed.size()));
}

void YamlValue::expect_map(std::span<const std::string_view> allowed) const {
  if (is_null()) return;  // an empty section: every field takes its default
  if (!node_.IsMap()) fail("expected a map of fields");
  std::vector<std::string> seen;
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar()) YamlValue(kv.first, file_, path_).fail("expected a field name, got a list or map as a key");
    const std::string key = kv.first.as<std::string>();
    const YamlValue here(kv.first, file_, path_.empty() ? key : path_ + "." + key);
    // YAML parsers keep one of two equal keys and drop the other without a word: refuse it.
    if (std::find(seen.begin(), seen.end(), key) != seen.end()) here.fail("field given twice");
    seen.push_back(key);
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    std::string list;
    std::string_view closest;
    std::size_t best = 1000;
    for (std::string_view a : allowed) {
      if (!list.empty()) list += ", ";
      list += a;
      const std::size_t d = edit_distance(key, a);
      if (d < best) {
        best = d;
        closest = a;
      }
    }
    std::string msg = "unknown field; expected one of: " + list;
    if (best <= 3) msg += " (did you mean '" + std::string(closest) + "'?)";
    here.fail(msg);
  }
}

bool YamlValue::has(std::string_view key) const { return node_.IsMap() && node_[std::string(key)]; }

YamlValue YamlValue::at(std::string_view key) const {
  auto child = find(key);
  if (!child) fail("missing required field '" + std::string(key) + "'");
  return *child;
}

std::optional<YamlValue> YamlValue::find(std::string_view key) const {
  if (!node_.IsMap()) return std::nullopt;
  YAML::Node c = node_[std::string(key)];
  if (!c) return std::nullopt;
  return YamlValue(c, file_, path_.empty() ? std::string(key) : path_ + "." + std::string(key));
}

YamlValue YamlValue::operator[](std::size_t i) const {
  if (!node_.IsSequence()) fail("expected a list");
  return {node_[i], file_, path_ + "[" + std::to_string(i) + "]"};
}

double YamlValue::as_double() const {
  if (!node_.IsScalar()) fail("expected a number");
  try {
    const double v = node_.as<double>();
    if (!std::isfinite(v)) fail("expected a finite number");
    return v;
  } catch (const YAML::Exception&) {
    fail("expected a number, got '" + node_.Scalar() + "'");
  }
}

int YamlValue::as_int() const {
  if (!node_.IsScalar()) fail("expected an integer");
  // Decimal digits with an optional minus sign, within int's range: yaml-cpp would also take
  // 0x10 and read 010 as octal 8.
  const std::string& t = node_.Scalar();
  int v = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (t.empty() || ec != std::errc() || end != t.data() + t.size()) {
    fail("expected an integer (decimal, -2147483648 to 2147483647), got '" + t + "'");
  }
  return v;
}

std::uint64_t YamlValue::as_uint64() const {
  if (!node_.IsScalar()) fail("expected a non-negative integer");
  const std::string& t = node_.Scalar();
  std::uint64_t v = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  // from_chars takes digits only (no sign, no spaces), refuses what does not fit, and must use it all.
  if (t.empty() || ec != std::errc() || end != t.data() + t.size()) {
    fail("expected a non-negative integer up to 18446744073709551615, got '" + t + "'");
  }
  return v;
}

bool YamlValue::as_bool() const {
  if (!node_.IsScalar()) fail("expected true or false");
  try {
    return node_.as<bool>();
  } catch (const YAML::Exception&) {
    fail("expected true or false, got '" + node_.Scalar() + "'");
  }
}

std::string YamlValue::as_string() const {
  if (!node_.IsScalar()) fail("expected a string");
  return node_.Scalar();
}

std::vector<double> YamlValue::as_doubles() const {
  if (!node_.IsSequence()) fail("expected a list of numbers");
  std::vector<double> out;
  for (std::size_t i = 0; i < node_.size(); ++i) out.push_back((*this)[i].as_double());
  return out;
}

double YamlValue::get(std::string_view key, double fallback) const {
  auto c = find(key);
  return c ? c->as_double() : fallback;
}
int YamlValue::get(std::string_view key, int fallback) const {
  auto c = find(key);
  return c ? c->as_int() : fallback;
}
std::uint64_t YamlValue::get_uint64(std::string_view key, std::uint64_t fallback) const {
  auto c = find(key);
  return c ? c->as_uint64() : fallback;
}
bool YamlValue::get(std::string_view key, bool fallback) const {
  auto c = find(key);
  return c ? c->as_bool() : fallback;
}
std::string YamlValue::get(std::string_view key, const char* fallback) const {
  auto c = find(key);
  return c ? c->as_string() : std::string(fallback);
}

}  // namespace ctp::io
