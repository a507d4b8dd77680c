#include "ctp/io/intersection_file.h"

#include <sstream>

#include "ctp/common/error.h"
#include "ctp/io/params_yaml.h"

namespace ctp::io {

namespace {

void read_arms(const YamlValue& arms, intersection::IntersectionSpec& spec, FieldLocations& where) {
  arms.expect_map({"all", "north", "east", "south", "west"});
  intersection::ArmSpec base;
  if (auto all = arms.find("all")) {
    where.record(*all);
    YamlParamReader::read_section(*all, base, where);
  }
  for (intersection::Arm a : intersection::kArms) {
    spec.arm(a) = base;
    if (auto one = arms.find(intersection::to_string(a))) {
      where.record(*one);
      YamlParamReader::read_section(*one, spec.arm(a), where);
    }
  }
}

}  // namespace

intersection::IntersectionSpec parse_intersection(const YamlValue& root) {
  intersection::IntersectionSpec spec;
  FieldLocations where;
  where.record(root);
  YamlParamReader::read_section(root, spec, where, {"arms", "ego", "paths"});
  if (auto arms = root.find("arms")) {
    where.record(*arms);
    read_arms(*arms, spec, where);
  }
  if (auto ego = root.find("ego")) {
    where.record(*ego);
    intersection::EgoLaneSection view{spec};
    YamlParamReader::read_section(*ego, view, where);
  }
  if (auto p = root.find("paths")) {
    where.record(*p);
    YamlParamReader::read_section(*p, spec.paths, where);
  }
  try {
    spec.validate(root.path());
    intersection::EgoLaneSection view{spec};  // its ranges (lane, target_lane) before the geometry's checks
    params::validate(view, params::join_path(root.path(), "ego"));
    const intersection::Intersection check{spec};
  } catch (const FieldError& e) {
    where.fail(e, root);
  } catch (const Error& e) {
    throw InvalidInputError(root.location() + ": " + e.what());
  }
  return spec;
}

intersection::PathParams parse_path_params(const YamlValue& p, intersection::PathParams base) {
  FieldLocations where;
  YamlParamReader::read_section(p, base, where);
  return base;
}

intersection::PathParams load_path_params_file(const std::string& path, intersection::PathParams base) {
  const YamlValue root = YamlValue::load_file(path);
  root.expect_map({"paths"});
  read_params(root.at("paths"), base);
  return base;
}

intersection::IntersectionSpec load_intersection_file(const std::string& path) { return parse_intersection(YamlValue::load_file(path)); }

std::string to_yaml(const intersection::Intersection& x) {
  const intersection::IntersectionSpec& s = x.spec();
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value << s.name;
  out << YAML::Key << "traffic" << YAML::Value << std::string(intersection::to_string(s.traffic));
  out << YAML::Key << "stop_line_setback_m" << YAML::Value << s.stop_line_setback_m;
  out << YAML::Key << "arm_length_m" << YAML::Value << s.arm_length_m;
  out << YAML::Key << "arms" << YAML::Value << YAML::BeginMap;
  for (intersection::Arm a : intersection::kArms) {
    const intersection::ArmSpec& arm = s.arm(a);
    out << YAML::Key << std::string(intersection::to_string(a)) << YAML::Value << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "lanes_in" << YAML::Value << arm.lanes_in;
    out << YAML::Key << "lanes_out" << YAML::Value << arm.lanes_out;
    out << YAML::Key << "lane_width_m" << YAML::Value << arm.lane_width_m;
    out << YAML::Key << "stop_line_m" << YAML::Value << x.stop_line_m(a);
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  out << YAML::Key << "ego" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "approach" << YAML::Value << std::string(intersection::to_string(s.ego_approach));
  out << YAML::Key << "lane" << YAML::Value << s.ego_lane;
  out << YAML::Key << "target_lane" << YAML::Value << s.ego_target_lane;
  out << YAML::EndMap;
  out << YAML::Key << "paths" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "ratios" << YAML::Value << YAML::Flow << s.paths.ratios;
  out << YAML::Key << "min_turn_radius_m" << YAML::Value << s.paths.min_turn_radius_m;
  out << YAML::Key << "goal_beyond_exit_m" << YAML::Value << s.paths.goal_beyond_exit_m;
  out << YAML::Key << "conflict_distance_m" << YAML::Value << s.paths.conflict_distance_m;
  // The fields the paper profile sets, where they differ from the defaults (read back the same).
  const intersection::PathParams defaults{};
  if (s.paths.transition_m != defaults.transition_m) out << YAML::Key << "transition_m" << YAML::Value << s.paths.transition_m;
  if (s.paths.road_geometry_path != defaults.road_geometry_path) out << YAML::Key << "road_geometry_path" << YAML::Value << s.paths.road_geometry_path;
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
