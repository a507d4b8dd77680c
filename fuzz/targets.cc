#include "targets.h"

#include <exception>
#include <filesystem>
#include <typeinfo>

#include "ctp/common/error.h"
#include "ctp/intersection/intersection.h"
#include "ctp/interaction/tracks.h"
#include "ctp/io/intersection_file.h"
#include "ctp/io/scenario_file.h"
#include "ctp/io/sweep_file.h"
#include "ctp/io/yaml_reader.h"
#include "ctp/maps/junctions.h"
#include "ctp/maps/lanelet_map.h"
#include "ctp/maps/map_turns.h"
#include "ctp/problems/solve.h"
#include "flags.h"

namespace ctp::fuzz {
namespace {

// Relative paths in scenario and sweep files resolve against the shipped scenarios.
const std::string kBaseDir = CTP_FUZZ_SOURCE_DIR "/data/scenarios";

io::YamlValue yaml(const std::string& bytes) { return io::YamlValue::load_string(bytes, "fuzz.yaml"); }

void scenario_yaml(const std::string& bytes) { (void)io::parse_scenario(yaml(bytes), kBaseDir); }

void intersection_yaml(const std::string& bytes) {
  const intersection::Intersection x{io::parse_intersection(yaml(bytes))};
  (void)x.ego_paths();
}

void paths_yaml(const std::string& bytes) {
  const io::YamlValue root = yaml(bytes);
  (void)io::parse_path_params(root.at("paths"), {});
}

void sweep_yaml(const std::string& bytes) {
  const eval::SweepSpec s = io::parse_sweep(yaml(bytes), kBaseDir);
  (void)eval::make_episode(s, s.num_episodes() - 1);
}

void lanelet_osm(const std::string& bytes) {
  const maps::LaneletMap map = maps::parse_lanelet_map(bytes, "fuzz.osm", maps::UtmProjector(0.0, 0.0));
  (void)maps::find_map_turns(map, {}, "fuzz.osm");
}

void tracks_csv(const std::string& bytes) { (void)interaction::parse_tracks(bytes, "fuzz.csv"); }

void report_json(const std::string& bytes) { (void)problems::pool_reports({{"a.json", bytes}, {"b.json", bytes}}); }

constexpr Target kTargets[] = {
    {"scenario_yaml", scenario_yaml}, {"intersection_yaml", intersection_yaml}, {"paths_yaml", paths_yaml},
    {"sweep_yaml", sweep_yaml},       {"lanelet_osm", lanelet_osm},             {"tracks_csv", tracks_csv},
    {"report_json", report_json},     {"flags", parse_flags},
};

}  // namespace

std::span<const Target> targets() { return kTargets; }

const Target* find_target(std::string_view name) {
  for (const Target& t : kTargets) {
    if (name == t.name) return &t;
  }
  return nullptr;
}

std::string run_target(const Target& t, const std::string& bytes) {
  try {
    t.parse(bytes);
  } catch (const Error&) {
    // Bad input, refused with a message: what a parser must do.
  } catch (const std::exception& e) {
    return std::string(typeid(e).name()) + ": " + e.what();
  } catch (...) {
    return "an exception that is not a std::exception";
  }
  return {};
}

}  // namespace ctp::fuzz
