// Every declared parameter with bounds (common/params.h), in every YAML kind that reads it, set
// below its minimum, above its maximum and to a value of the wrong type: the reader throws the
// input error, and its message names the file and the line of that field, the field and the value
// the user gave (issue: "every error names the file, line and field and reports the value").

#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "ctp/common/error.h"
#include "ctp/common/params.h"
#include "ctp/eval/sweep.h"
#include "ctp/io/intersection_file.h"
#include "ctp/io/scenario_file.h"
#include "ctp/io/sweep_file.h"

namespace ctp::io {
namespace {

namespace fs = std::filesystem;

/// One out-of-range (or ill-typed) value for one field: where it goes in the document (keys, and
/// list indices as numbers), what the message must quote.
struct Case {
  std::vector<std::string> keys;  ///< from the document's root; "#0" is the first entry of a list
  std::string field;              ///< the field's name
  std::string value;              ///< as written in the file (and quoted by the message)
  bool list = false;              ///< the field is a list: the value goes in as its one entry
};

template <typename T>
struct Element {
  using type = T;
};
template <typename T>
struct Element<std::optional<T>> {
  using type = T;
};
template <typename T, typename A>
struct Element<std::vector<T, A>> {
  using type = T;
};

/// The text of `v` for a field of number type T (integers without a decimal point).
template <typename T>
std::string number_text(double v) {
  if constexpr (std::integral<T>) {
    return std::to_string(static_cast<long long>(v));
  } else {
    return params::format_number(v);
  }
}

/// Walks a declaration (describe()) and makes the cases of every bounded number field: a value
/// below the range, one above it, and a word where a number belongs.
class CaseMaker {
 public:
  CaseMaker(std::vector<std::string> prefix, std::vector<Case>& out) : prefix_(std::move(prefix)), out_(out) {}

  template <typename T>
  void field(T&, const params::Spec& spec) {
    using V = typename Element<T>::type;
    if constexpr (params::Number<V>) {
      if (!spec.range.bounded()) return;
      const bool list = params::is_vector<T>::value;
      const params::Range& r = spec.range;
      if (r.lo != -params::kInf) add(spec, number_text<V>(r.lo_open ? r.lo : std::floor(r.lo) - 1.0), list);
      if (r.hi != params::kInf) add(spec, number_text<V>(r.hi_open ? r.hi : std::floor(r.hi) + 1.0), list);
      add(spec, "fast", list);
    }
  }
  template <typename S>
  void group(S& sub, const params::Spec& spec) {
    std::vector<std::string> p = prefix_;
    p.emplace_back(spec.name);
    CaseMaker inner(std::move(p), out_);
    sub.describe(inner);
  }
  template <typename S>
  void flatten(S& sub) {
    sub.describe(*this);
  }

 private:
  void add(const params::Spec& spec, std::string value, bool list) {
    Case c{prefix_, std::string(spec.name), std::move(value), list};
    c.keys.emplace_back(spec.name);
    out_.push_back(std::move(c));
  }
  std::vector<std::string> prefix_;
  std::vector<Case>& out_;
};

template <typename S>
void cases_of(S p, std::vector<std::string> prefix, std::vector<Case>& out, const std::vector<std::string>& skip = {}) {
  std::vector<Case> all;
  CaseMaker m(std::move(prefix), all);
  p.describe(m);
  for (Case& c : all) {
    if (std::find(skip.begin(), skip.end(), c.field) == skip.end()) out.push_back(std::move(c));
  }
}

/// The node at `keys` below `root` (created as maps, or as the given list entry).
YAML::Node at(YAML::Node root, const std::vector<std::string>& keys) {
  YAML::Node n = root;
  for (const std::string& k : keys) {
    if (k[0] == '#') {
      n.reset(n[std::stoi(k.substr(1))]);
    } else {
      n.reset(n[k]);
    }
  }
  return n;
}

/// A kind of YAML file: a valid document, the cases of the fields it reads, and its reader.
struct Kind {
  std::string name;
  std::string base;  ///< a valid file of this kind
  std::vector<Case> cases;
  std::function<void(const std::string&)> read;
};

std::vector<Kind> kinds(const fs::path& dir) {
  std::ofstream(dir / "x.yaml") << "arms: {all: {lanes_in: 2, lanes_out: 2, lane_width_m: 3.5}}\n";
  std::vector<Kind> out;
  {
    Kind k{"scenario", "name: s\nintersection: x.yaml\nego: {distance_m: 20, speed_mps: 6}\n"
                       "oncoming:\n  - {approach: north, lane: 0, intention: straight, distance_m: 28, speed_mps: 8, change_at_s: 1, change_to: left}\n"
                       "planner:\n  budget: {iterations: 10}\nrun: {seed: 1, time_limit_s: 40}\n", {}, [](const std::string& f) { (void)load_scenario_file(f); }};
    eval::Scenario s;
    cases_of(s.ego, {"ego"}, k.cases);
    cases_of(sim::OncomingSpec{}, {"oncoming", "#0"}, k.cases);
    cases_of(s.planner, {"planner"}, k.cases);
    cases_of(s.budget, {"planner", "budget"}, k.cases);
    cases_of(s.world, {"run"}, k.cases);
    std::vector<Case> ratios;
    cases_of(intersection::PathParams{}, {"planner"}, ratios);
    for (Case& c : ratios) {
      if (c.field == "ratios") k.cases.push_back(c);
    }
    out.push_back(std::move(k));
  }
  {
    Kind k{"sweep", "name: w\nplanners:\n  - {name: ctp, kind: pomdp}\n  - {name: gap, kind: gap_acceptance}\n"
                    "scenarios: {intentions: [straight]}\nplanner:\n  budget: {iterations: 10}\nrun: {time_limit_s: 40}\n", {},
           [](const std::string& f) { (void)load_sweep_file(f); }};
    eval::SweepSpec s;
    cases_of(s, {}, k.cases, {"draws"});  // draws: random mode only (its own case below)
    eval::PlannerSpec pomdp;
    std::vector<std::string> rule_keys;  // a POMDP planner takes none of the rule-based agents' fields
    for (std::string_view key : params::keys_of(pomdp.rule)) rule_keys.emplace_back(key);
    cases_of(pomdp, {"planners", "#0"}, k.cases, rule_keys);
    cases_of(pomdp.rule, {"planners", "#1"}, k.cases);
    cases_of(s.space, {"scenarios"}, k.cases);
    cases_of(s.base.planner, {"planner"}, k.cases, {"told_within_m"});  // chosen per planner (planners[0] above)
    cases_of(s.base.budget, {"planner", "budget"}, k.cases);
    cases_of(s.base.world, {"run"}, k.cases);
    out.push_back(std::move(k));
  }
  {
    Kind k{"sweep (random mode)", "name: w\nmode: random\ndraws: 2\nplanners:\n  - {name: ctp, kind: pomdp}\n"
                                  "scenarios: {intentions: [straight]}\nplanner:\n  budget: {iterations: 10}\n", {},
           [](const std::string& f) { (void)load_sweep_file(f); }};
    std::vector<Case> all;
    cases_of(eval::SweepSpec{}, {}, all);
    for (Case& c : all) {
      if (c.field == "draws") k.cases.push_back(c);
    }
    out.push_back(std::move(k));
  }
  {
    Kind k{"intersection", "arms: {all: {lanes_in: 2, lanes_out: 2, lane_width_m: 3.5}}\n", {},
           [](const std::string& f) { (void)load_intersection_file(f); }};
    intersection::IntersectionSpec s;
    cases_of(s, {}, k.cases);
    cases_of(intersection::ArmSpec{}, {"arms", "all"}, k.cases);
    cases_of(intersection::ArmSpec{}, {"arms", "north"}, k.cases);
    intersection::EgoLaneSection view{s};
    cases_of(view, {"ego"}, k.cases);
    cases_of(s.paths, {"paths"}, k.cases);
    out.push_back(std::move(k));
  }
  {
    Kind k{"paths", "paths: {}\n", {}, [](const std::string& f) { (void)load_path_params_file(f, {}); }};
    cases_of(intersection::PathParams{}, {"paths"}, k.cases);
    out.push_back(std::move(k));
  }
  return out;
}

TEST(RangeErrors, EveryBoundedParameterOutOfRangeNamesFileLineFieldAndValue) {
  const fs::path dir = fs::temp_directory_path() / ("ctp_range_errors_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::size_t n = 0;
  for (const Kind& k : kinds(dir)) {
    ASSERT_NO_THROW(k.read([&] {
      const fs::path f = dir / "valid.yaml";
      std::ofstream(f) << k.base;
      return f.string();
    }())) << k.name << ": the base document must be valid";
    for (const Case& c : k.cases) {
      YAML::Node doc = YAML::Load(k.base);
      YAML::Node v = at(doc, c.keys);
      if (c.list) {
        YAML::Node seq(YAML::NodeType::Sequence);
        seq.push_back(YAML::Load(c.value));
        v = seq;
      } else {
        v = YAML::Load(c.value);
      }
      YAML::Emitter e;
      e << doc;
      const fs::path f = dir / "case.yaml";
      std::ofstream(f, std::ios::trunc) << e.c_str() << "\n";
      // The line of the field's value, as the file has it.
      const YAML::Node again = at(YAML::LoadFile(f.string()), c.keys);
      const int line = (c.list ? again[0] : again).Mark().line + 1;
      const std::string where = k.name + ": " + c.field + " = " + c.value;
      std::string message;
      try {
        k.read(f.string());
      } catch (const InvalidInputError& err) {
        message = err.what();
      }
      ++n;
      ASSERT_FALSE(message.empty()) << where << ": accepted\n" << e.c_str();
      EXPECT_NE(message.find(f.string() + ":" + std::to_string(line) + ":"), std::string::npos) << where << ": line " << line << ": " << message;
      EXPECT_NE(message.find(c.field), std::string::npos) << where << ": " << message;
      EXPECT_NE(message.find(c.value), std::string::npos) << where << ": " << message;
    }
  }
  std::cout << "[ RangeErrors ] " << n << " cases\n";
  EXPECT_GT(n, 300u);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ctp::io
