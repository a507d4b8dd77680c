// Scenario files that name a Lanelet2 map and a movement instead of a parametric intersection
// (on a synthetic map the test writes), and `${VAR}` expansion in the map path.
#include "ctp/io/scenario_file.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "ctp/common/error.h"
#include "ctp/common/testing/error_message.h"
#include "ctp/maps/test_fixtures.h"

namespace ctp::io {
namespace {

namespace fx = ctp::maps::testing;

// A crossing large enough for the default ratios.
fx::FourWaySpec big() {
  fx::FourWaySpec s;
  s.box_half_m = 12.0;
  return s;
}

struct MapScenario {
  std::filesystem::path dir;
  std::filesystem::path map;
  explicit MapScenario(const std::string& name, fx::FourWaySpec spec = big()) : dir(fx::temp_dir(name)) {
    map = dir / "maps" / "fourway.osm";
    std::filesystem::create_directories(map.parent_path());
    fx::write_file(map, fx::four_way_osm(spec));
  }
  std::filesystem::path write(const std::string& yaml) const {
    const auto p = dir / "scenario.yaml";
    fx::write_file(p, yaml);
    return p;
  }
};

std::string error_of(const std::filesystem::path& p) {
  return ctp::testing::error_message([&] { return load_scenario_file(p.string()); });
}

TEST(MapScenario, RunsAClosedLoopEpisodeOnTheMapsGeometry) {
  const MapScenario m("ctp_map_scenario");
  // The fixture's left turn from the south approach, heading north, is "N>W"; the vehicle from
  // the opposite (north) arm goes straight.
  const auto p = m.write(R"(name: fourway_left
intersection: {map: maps/fourway.osm, movement: N>W}
ego: {distance_m: 15, speed_mps: 5}
oncoming:
  - {approach: north, intention: straight, distance_m: 25, speed_mps: 8}
planner: {budget: {iterations: 300}}
run: {seed: 3, time_limit_s: 40}
)");
  const eval::Scenario s = load_scenario_file(p.string());
  ASSERT_NE(s.intersection.site, nullptr);
  EXPECT_EQ(s.intersection.ego_approach, intersection::Arm::south);
  const sim::EpisodeResult r = eval::run_scenario(s);
  EXPECT_EQ(r.metrics.outcome, sim::Outcome::goal);
  EXPECT_FALSE(r.metrics.too_close) << r.metrics.min_distance_m.value_or(-1.0);
  ASSERT_TRUE(r.metrics.time_to_pass_s.has_value());
  // The resolved parameters say which map and movement, and which approach each arm is.
  const nlohmann::json j = eval::to_json(s);
  EXPECT_EQ(j["intersection"]["movement"], "N>W");
  EXPECT_EQ(j["intersection"]["arms"]["north"]["approach"], "S");
  EXPECT_NE(j["intersection"]["map"].get<std::string>().find("fourway.osm"), std::string::npos);
}

// `run.car_following` (on unless the file says false) reaches the world and the resolved
// parameters; anything but a boolean is an error naming the field.
// A file name the system cannot look up (found by the fuzzer: it escaped as std::filesystem_error)
// is an error naming the field and the reason.
TEST(ScenarioFile, AFileNameTooLongIsAnErrorNotAnEscape) {
  for (const std::string field : {"intersection: ", "intersection:\n  map: "}) {
    const std::string text = field + std::string(5000, 'x') + ".yaml\n";
    try {
      (void)parse_scenario(YamlValue::load_string(text, "s.yaml"), "/tmp");
      ADD_FAILURE() << "expected an error";
    } catch (const InvalidInputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("s.yaml:", 0), 0U) << e.what();
      EXPECT_NE(std::string(e.what()).find("File name too long"), std::string::npos) << std::string(e.what()).substr(0, 400);
    }
  }
}

TEST(ScenarioFile, CarFollowingIsARunField) {
  const MapScenario m("ctp_car_following");
  eval::Scenario s = load_scenario_file(m.write("name: cf\nrun: {car_following: false}\n").string());
  EXPECT_FALSE(s.world.car_following);
  EXPECT_EQ(eval::to_json(s)["run"]["car_following"], false);
  s = load_scenario_file(m.write("name: cf\n").string());
  EXPECT_TRUE(s.world.car_following);
  EXPECT_EQ(eval::to_json(s)["run"]["car_following"], true);
  EXPECT_NE(error_of(m.write("name: cf\nrun: {car_following: maybe}\n")).find("car_following"), std::string::npos);
}

TEST(MapScenario, AnApproachMayBeNamedAsTheMapNamesIt) {
  const MapScenario m("ctp_map_scenario_names");
  const auto p = m.write(R"(intersection: {map: maps/fourway.osm, movement: N>W}
oncoming:
  - {approach: S, intention: left, distance_m: 25, speed_mps: 8}
  - {approach: W, intention: straight, distance_m: 30, speed_mps: 6}
planner: {budget: {iterations: 50}}
)");
  const eval::Scenario s = load_scenario_file(p.string());
  ASSERT_EQ(s.oncoming.size(), 2u);
  EXPECT_EQ(s.oncoming[0].approach, intersection::Arm::north);  // the southbound approach comes from the north
  EXPECT_EQ(s.oncoming[1].approach, intersection::Arm::east);   // the westbound one from the east
}

TEST(MapScenario, BadMapReferencesAreClearErrors) {
  fx::FourWaySpec tee = big();
  tee.roads = {true, false, true, true};  // no east road
  const MapScenario m("ctp_map_scenario_errors", tee);
  std::string e = error_of(m.write("intersection: {map: maps/missing.osm, movement: N>W}\n"));
  EXPECT_NE(e.find("scenario.yaml:1:"), std::string::npos) << e;
  EXPECT_NE(e.find("does not exist"), std::string::npos) << e;
  e = error_of(m.write("intersection: {map: maps/fourway.osm, movement: Q>W}\n"));
  EXPECT_NE(e.find("expected one of"), std::string::npos) << e;
  e = error_of(m.write("intersection: {map: maps/fourway.osm, movment: N>W}\n"));
  EXPECT_NE(e.find("movement"), std::string::npos) << e;  // did you mean
  e = error_of(m.write(R"(intersection: {map: maps/fourway.osm, movement: N>W}
oncoming:
  - {approach: east, intention: straight, distance_m: 25, speed_mps: 8}
)"));
  EXPECT_NE(e.find("oncoming[0]"), std::string::npos) << e;
  EXPECT_NE(e.find("east arm (no approach"), std::string::npos) << e;
  e = error_of(m.write(R"(intersection: {map: maps/fourway.osm, movement: N>W}
oncoming:
  - {approach: north, intention: left, distance_m: 25, speed_mps: 8}
)"));
  EXPECT_NE(e.find("no left movement from the north arm"), std::string::npos) << e;
  e = error_of(m.write(R"(intersection: {map: maps/fourway.osm}
oncoming:
  - {approach: up, intention: straight}
)"));
  EXPECT_NE(e.find("or an approach of the map"), std::string::npos) << e;
  e = error_of(m.write(R"(intersection: {map: maps/fourway.osm, movement: N>W}
oncoming:
  - {approach: north, lane: 1, intention: straight}
)"));
  EXPECT_NE(e.find("lane 0 only"), std::string::npos) << e;
}

TEST(MapScenario, LearntRatiosPlugInThroughAPathsFile) {
  const MapScenario m("ctp_map_scenario_paths_file");
  fx::write_file(m.dir / "ratios_N_to_W.yaml", "paths:\n  ratios: [0.15, 0.4, 0.55]\n  min_turn_radius_m: 4.0\n");
  eval::Scenario s = load_scenario_file(
      m.write("intersection: {map: maps/fourway.osm, movement: N>W}\nplanner: {paths_file: ratios_N_to_W.yaml}\n").string());
  EXPECT_EQ(s.intersection.paths.ratios, (std::vector<double>{0.15, 0.4, 0.55}));
  EXPECT_DOUBLE_EQ(s.intersection.paths.min_turn_radius_m, 4.0);
  // planner.ratios still overrides the file's.
  s = load_scenario_file(
      m.write("intersection: {map: maps/fourway.osm, movement: N>W}\nplanner: {paths_file: ratios_N_to_W.yaml, ratios: [0.3]}\n")
          .string());
  EXPECT_EQ(s.intersection.paths.ratios, (std::vector<double>{0.3}));
  fx::write_file(m.dir / "bad_ratios.yaml", "paths:\n  ratios: [0.6, 0.2]\n");
  const std::string e =
      error_of(m.write("intersection: {map: maps/fourway.osm, movement: N>W}\nplanner: {paths_file: bad_ratios.yaml}\n"));
  EXPECT_NE(e.find("bad_ratios.yaml"), std::string::npos) << e;
  EXPECT_NE(error_of(m.write("planner: {paths_file: nowhere.yaml}\n")).find("does not exist"), std::string::npos);
}

TEST(ExpandVariables, ReplacesSetVariablesAndFallsBackToDefaults) {
  ::setenv("CTP_TEST_EXPAND", "/data/here", 1);
  ::unsetenv("CTP_TEST_UNSET");
  EXPECT_EQ(expand_variables("${CTP_TEST_EXPAND}/maps/x.osm", "f"), "/data/here/maps/x.osm");
  EXPECT_EQ(expand_variables("${CTP_TEST_EXPAND:-../d}/x", "f"), "/data/here/x");
  EXPECT_EQ(expand_variables("${CTP_TEST_UNSET:-../d}/x", "f"), "../d/x");
  EXPECT_EQ(expand_variables("plain/path.osm", "f"), "plain/path.osm");
  EXPECT_THROW((void)expand_variables("${CTP_TEST_UNSET}/x", "f"), InvalidInputError);
  EXPECT_THROW((void)expand_variables("${CTP_TEST_EXPAND/x", "f"), InvalidInputError);
  EXPECT_THROW((void)expand_variables("${}/x", "f"), InvalidInputError);
  try {
    (void)expand_variables("${CTP_TEST_UNSET}/x", "file.yaml:3:8: intersection.map");
  } catch (const InvalidInputError& e) {
    EXPECT_NE(std::string(e.what()).find("file.yaml:3:8: intersection.map: environment variable CTP_TEST_UNSET is not set"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace ctp::io
