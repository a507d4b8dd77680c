#include "ctp/io/scenario_file.h"

#include <cstdlib>
#include <filesystem>

#include "ctp/common/error.h"
#include "ctp/io/intersection_file.h"
#include "ctp/io/params_yaml.h"
#include "ctp/leftturn/profile.h"
#include "ctp/maps/lanelet_map.h"
#include "ctp/maps/map_site.h"

namespace ctp::io {

namespace {

// An arm name, or for a map site also the map's name of the approach (e.g. "N2").
intersection::Arm parse_approach(const YamlValue& a, const intersection::IntersectionSpec& x) {
  const std::string t = a.as_string();
  if (x.site) {
    for (intersection::Arm arm : intersection::kArms) {
      if (!x.site->arm_names[static_cast<int>(arm)].empty() && x.site->arm_names[static_cast<int>(arm)] == t) return arm;
    }
  }
  try {
    return intersection::parse_arm(t, a.where());
  } catch (const InvalidInputError& e) {
    if (!x.site) throw;
    std::string names;
    for (intersection::Arm arm : intersection::kArms) {
      const std::string& n = x.site->arm_names[static_cast<int>(arm)];
      if (!n.empty()) names += (names.empty() ? "" : ", ") + n + " (" + std::string(intersection::to_string(arm)) + ")";
    }
    throw InvalidInputError(std::string(e.what()) + "; or an approach of the map, named by its direction of travel: " + names);
  }
}

}  // namespace

std::string expand_variables(const std::string& text, const std::string& where) {
  std::string out;
  std::size_t i = 0;
  while (i < text.size()) {
    if (text.compare(i, 2, "${") != 0) {
      out += text[i++];
      continue;
    }
    const std::size_t close = text.find('}', i);
    if (close == std::string::npos) throw InvalidInputError(where + ": '${' without a closing '}' in '" + text + "'");
    const std::string inner = text.substr(i + 2, close - i - 2);
    const std::size_t dash = inner.find(":-");
    const std::string name = inner.substr(0, dash);
    if (name.empty() || name.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_") != std::string::npos) {
      throw InvalidInputError(where + ": '${" + inner + "}': expected ${NAME} or ${NAME:-default}");
    }
    const char* value = std::getenv(name.c_str());
    if (value != nullptr && *value != '\0') {
      out += value;
    } else if (dash != std::string::npos) {
      out += inner.substr(dash + 2);
    } else {
      throw InvalidInputError(where + ": environment variable " + name + " is not set (write ${" + name +
                              ":-default} for a fallback)");
    }
    i = close + 1;
  }
  return out;
}

namespace {

/// A file a field names must exist; a name the system cannot look up (too long, a loop of links)
/// is named with the reason instead of escaping as std::filesystem_error.
void require_file(const YamlValue& field, const std::filesystem::path& f, const std::string& what) {
  std::error_code ec;
  const bool there = std::filesystem::exists(f, ec);
  if (ec) field.fail(what + " '" + f.string().substr(0, 300) + "': " + ec.message());
  if (!there) field.fail(what + " '" + f.string() + "' does not exist");
}

}  // namespace

// intersection: {map: FILE.osm, movement: S>E, paths: {...}}: a left-turn movement of a Lanelet2
// map, with the path parameters of an intersection file's `paths:` section.
intersection::IntersectionSpec parse_map_intersection(const YamlValue& x, const std::string& base_dir) {
  x.expect_map({"map", "movement", "route_beyond_m", "paths"});
  const YamlValue m = x.at("map");
  std::filesystem::path f = expand_variables(m.as_string(), m.where());
  if (f.is_relative()) f = std::filesystem::path(base_dir) / f;
  f = f.lexically_normal();
  require_file(m, f, "map file");
  const std::string movement = x.get("movement", "");
  if (x.has("movement") && movement.empty()) x.at("movement").fail("expected a movement such as S>E (omit the field for the map's first)");
  const double beyond_m = x.get("route_beyond_m", 30.0);
  if (!(beyond_m >= 5.0 && beyond_m <= 500.0)) x.fail("route_beyond_m: expected 5 to 500 m");
  maps::MapSite ms;
  try {
    ms = maps::build_map_site(maps::load_lanelet_map(f), movement, {}, beyond_m);
  } catch (const InvalidInputError& e) {
    x.fail(e.what());
  }
  intersection::IntersectionSpec spec;
  spec.name = f.filename().string() + " " + ms.movement;
  spec.ego_approach = ms.ego_arm;
  spec.site = ms.site;
  if (auto p = x.find("paths")) spec.paths = parse_path_params(*p, spec.paths);
  return spec;
}

intersection::IntersectionSpec parse_intersection_entry(const YamlValue& x, const std::string& base_dir) {
  if (x.is_map() && x.find("map")) return parse_map_intersection(x, base_dir);
  if (x.is_map()) return parse_intersection(x);
  std::filesystem::path f = x.as_string();
  if (f.is_relative()) f = std::filesystem::path(base_dir) / f;
  require_file(x, f, "intersection file");
  return load_intersection_file(f.string());
}

namespace {

sim::OncomingSpec read_oncoming(const YamlValue& v, const intersection::IntersectionSpec& x, FieldLocations& where) {
  // An empty list item (a stray "-") is more likely a slip than a wish for a default vehicle.
  if (v.is_null()) v.fail("an empty list item; expected a vehicle's fields ({} for every default)");
  where.record(v);
  sim::OncomingSpec o;
  YamlParamReader::read_section(v, o, where, {"approach"});
  if (auto a = v.find("approach")) o.approach = parse_approach(*a, x);
  // A change of mind needs both its time and its new intention.
  if (v.has("change_at_s") != v.has("change_to")) {
    v.fail("change_at_s and change_to: give both (a change of mind at a time, to an intention) or neither");
  }
  return o;
}

void read_oncoming_list(const YamlValue& o, eval::Scenario& s, FieldLocations& where) {
  if (o.is_null()) return;
  if (!o.is_sequence()) o.fail("expected a list of vehicles");
  if (o.size() > static_cast<std::size_t>(scene::kMaxOthers)) o.fail("at most 8 oncoming vehicles");
  for (std::size_t i = 0; i < o.size(); ++i) s.oncoming.push_back(read_oncoming(o[i], s.intersection, where));
}

}  // namespace

void read_planner(const YamlValue& p, eval::Scenario& s, const std::string& base_dir, FieldLocations& where) {
  where.record(p);
  // A profile first: the fields given beside it override it.
  if (auto pr = p.find("profile")) {
    where.record(*pr);
    const std::string name = pr->as_string();
    const auto profile = find_named<leftturn::Profile>(name);
    if (!profile) pr->fail("'" + name + "'; expected " + choices_of<leftturn::Profile>());
    leftturn::apply_profile(*profile, s.planner, s.intersection.paths);
  }
  YamlParamReader::read_section(p, s.planner, where, {"paths_file", "ratios", "budget", "profile"});
  if (auto f = p.find("paths_file")) {
    std::filesystem::path file = f->as_string();
    if (file.is_relative()) file = std::filesystem::path(base_dir) / file;
    require_file(*f, file, "path parameter file");
    s.intersection.paths = load_path_params_file(file.string(), s.intersection.paths);
  }
  YamlParamReader reader(p, where);
  params::Only<YamlParamReader> ratios("ratios", reader);
  s.intersection.paths.describe(ratios);
  if (auto b = p.find("budget")) {
    where.record(*b);
    s.budget = {};
    YamlParamReader::read_section(*b, s.budget, where);
  }
}

void validate_scenario(const eval::Scenario& s) {
  s.ego.validate("ego");
  for (std::size_t i = 0; i < s.oncoming.size(); ++i) s.oncoming[i].validate("oncoming[" + std::to_string(i) + "]");
  s.planner.validate("planner");
  s.budget.validate("planner.budget");
  s.world.validate("run");
  s.intersection.paths.validate("planner");
  const intersection::Intersection x{s.intersection};
  (void)x.ego_paths();
  for (std::size_t i = 0; i < s.oncoming.size(); ++i) {
    const auto& o = s.oncoming[i];
    const std::string f = "oncoming[" + std::to_string(i) + "]";
    if (o.approach == s.intersection.ego_approach) throw FieldError(f + ".approach", "that is the ego's own approach");
    try {
      (void)x.route_from(o.approach, o.lane, o.intention);
      if (o.change_at_s) (void)x.route_from(o.approach, o.lane, o.change_to);
    } catch (const InvalidInputError& e) {
      throw FieldError(f, e.what());
    }
  }
}

eval::Scenario parse_scenario(const YamlValue& root, const std::string& base_dir) {
  root.expect_map({"name", "intersection", "ego", "oncoming", "planner", "run"});
  eval::Scenario s;
  FieldLocations where;
  where.record(root);
  s.name = root.get("name", s.name.c_str());
  if (!params::is_utf8(s.name)) root.at("name").fail("expected UTF-8 text");
  if (auto x = root.find("intersection")) s.intersection = parse_intersection_entry(*x, base_dir);
  if (auto e = root.find("ego")) {
    where.record(*e);
    YamlParamReader::read_section(*e, s.ego, where);
  }
  if (auto o = root.find("oncoming")) read_oncoming_list(*o, s, where);
  if (auto p = root.find("planner")) read_planner(*p, s, base_dir, where);
  if (auto r = root.find("run")) {
    where.record(*r);
    YamlParamReader::read_section(*r, s.world, where, {"seed"});
    s.seed = r->get_uint64("seed", 1);
  }
  try {
    validate_scenario(s);
  } catch (const FieldError& e) {
    where.fail(e, root);
  } catch (const Error& e) {
    throw InvalidInputError(root.location() + ": " + e.what());
  }
  return s;
}

eval::Scenario load_scenario_file(const std::string& path) {
  return parse_scenario(YamlValue::load_file(path), std::filesystem::path(path).parent_path().string());
}

}  // namespace ctp::io
