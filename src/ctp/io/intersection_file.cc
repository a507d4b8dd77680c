#include "ctp/io/intersection_file.h"

#include <sstream>

#include "ctp/common/error.h"

namespace ctp::io {

namespace {

ix::ArmSpec parse_arm(const YamlValue& v, ix::ArmSpec arm) {
  v.expect_map({"lanes_in", "lanes_out", "lane_width_m", "stop_line_m"});
  arm.lanes_in = v.get("lanes_in", arm.lanes_in);
  arm.lanes_out = v.get("lanes_out", arm.lanes_out);
  arm.lane_width_m = v.get("lane_width_m", arm.lane_width_m);
  if (auto s = v.find("stop_line_m")) arm.stop_line_m = s->as_double();
  return arm;
}

// Runs a validation and prefixes its message with the file name.
template <typename F>
void with_file(const YamlValue& root, F&& f) {
  try {
    f();
  } catch (const InvalidInputError& e) {
    throw InvalidInputError(root.file() + ": " + (root.path().empty() ? "" : root.path() + ".") + e.what());
  }
}

}  // namespace

ix::IntersectionSpec parse_intersection(const YamlValue& root) {
  root.expect_map({"name", "traffic", "stop_line_setback_m", "arm_length_m", "arms", "ego", "paths"});
  ix::IntersectionSpec spec;
  spec.name = root.get("name", spec.name.c_str());
  if (auto t = root.find("traffic")) spec.traffic = ix::parse_traffic_side(t->as_string(), t->where());
  spec.stop_line_setback_m = root.get("stop_line_setback_m", spec.stop_line_setback_m);
  spec.arm_length_m = root.get("arm_length_m", spec.arm_length_m);
  if (auto arms = root.find("arms")) {
    arms->expect_map({"all", "north", "east", "south", "west"});
    ix::ArmSpec base;
    if (auto all = arms->find("all")) base = parse_arm(*all, base);
    for (ix::Arm a : ix::kArms) {
      spec.arm(a) = base;
      if (auto one = arms->find(ix::to_string(a))) spec.arm(a) = parse_arm(*one, base);
    }
  }
  if (auto ego = root.find("ego")) {
    ego->expect_map({"approach", "lane", "target_lane"});
    if (auto a = ego->find("approach")) spec.ego_approach = ix::parse_arm(a->as_string(), a->where());
    spec.ego_lane = ego->get("lane", spec.ego_lane);
    spec.ego_target_lane = ego->get("target_lane", spec.ego_target_lane);
  }
  if (auto p = root.find("paths")) spec.paths = parse_path_params(*p, spec.paths);
  with_file(root, [&] { ix::Intersection check{spec}; });
  return spec;
}

ix::PathParams parse_path_params(const YamlValue& p, ix::PathParams base) {
  p.expect_map({"ratios", "min_turn_radius_m", "goal_beyond_exit_m", "conflict_distance_m"});
  if (auto r = p.find("ratios")) base.ratios = r->as_doubles();
  base.min_turn_radius_m = p.get("min_turn_radius_m", base.min_turn_radius_m);
  base.goal_beyond_exit_m = p.get("goal_beyond_exit_m", base.goal_beyond_exit_m);
  base.conflict_distance_m = p.get("conflict_distance_m", base.conflict_distance_m);
  return base;
}

ix::PathParams load_path_params_file(const std::string& path, ix::PathParams base) {
  const YamlValue root = YamlValue::load_file(path);
  root.expect_map({"paths"});
  const ix::PathParams out = parse_path_params(root.at("paths"), base);
  with_file(root, [&] { out.validate("paths"); });
  return out;
}

ix::IntersectionSpec load_intersection_file(const std::string& path) { return parse_intersection(YamlValue::load_file(path)); }

std::string to_yaml(const ix::Intersection& x) {
  const ix::IntersectionSpec& s = x.spec();
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value << s.name;
  out << YAML::Key << "traffic" << YAML::Value << std::string(ix::to_string(s.traffic));
  out << YAML::Key << "stop_line_setback_m" << YAML::Value << s.stop_line_setback_m;
  out << YAML::Key << "arm_length_m" << YAML::Value << s.arm_length_m;
  out << YAML::Key << "arms" << YAML::Value << YAML::BeginMap;
  for (ix::Arm a : ix::kArms) {
    const ix::ArmSpec& arm = s.arm(a);
    out << YAML::Key << std::string(ix::to_string(a)) << YAML::Value << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "lanes_in" << YAML::Value << arm.lanes_in;
    out << YAML::Key << "lanes_out" << YAML::Value << arm.lanes_out;
    out << YAML::Key << "lane_width_m" << YAML::Value << arm.lane_width_m;
    out << YAML::Key << "stop_line_m" << YAML::Value << x.stop_line_m(a);
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  out << YAML::Key << "ego" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "approach" << YAML::Value << std::string(ix::to_string(s.ego_approach));
  out << YAML::Key << "lane" << YAML::Value << s.ego_lane;
  out << YAML::Key << "target_lane" << YAML::Value << s.ego_target_lane;
  out << YAML::EndMap;
  out << YAML::Key << "paths" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "ratios" << YAML::Value << YAML::Flow << s.paths.ratios;
  out << YAML::Key << "min_turn_radius_m" << YAML::Value << s.paths.min_turn_radius_m;
  out << YAML::Key << "goal_beyond_exit_m" << YAML::Value << s.paths.goal_beyond_exit_m;
  out << YAML::Key << "conflict_distance_m" << YAML::Value << s.paths.conflict_distance_m;
  out << YAML::EndMap;
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

std::vector<double> parse_ratio_list(const std::string& text, const std::string& field) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t used = 0;
      const double v = std::stod(item, &used);
      if (used != item.size()) throw std::invalid_argument(item);
      out.push_back(v);
    } catch (const std::exception&) {
      throw InvalidInputError(field + ": '" + item + "' is not a number; expected comma-separated ratios such as 0.2,0.4,0.6");
    }
  }
  if (out.empty()) throw InvalidInputError(field + ": expected comma-separated ratios such as 0.2,0.4,0.6");
  return out;
}

}  // namespace ctp::io
