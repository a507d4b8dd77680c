// End-to-end tests of the map commands, `ctp analyze-ctp` and `ctp paths --map`, on synthetic maps
// and tracks the test writes itself, and on the recorded MA scenario where the data is present.

#include <gtest/gtest.h>

#include "cli_test_util.h"
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "ctp/common/testing/interaction_data.h"
#include "ctp/interaction/test_fixtures.h"
#include "ctp/maps/lanelet_map.h"

namespace {

namespace fx = ctp::maps::testing;
namespace tfx = ctp::interaction::testing;

using ctp::clitest::Result;
using ctp::clitest::run;

using ctp::clitest::read;

struct Synthetic {
  std::filesystem::path dir;
  Synthetic() : dir(fx::temp_dir("cli_analyze")) {
    fx::FourWaySpec spec;
    spec.rotation_rad = 0.3;
    fx::write_file(dir / "map.osm", fx::four_way_osm(spec));
    std::filesystem::create_directories(dir / "tracks");
    std::int64_t id = 1;
    for (int file = 0; file < 2; ++file) {
      std::vector<ctp::interaction::Track> tracks;
      for (double y : {-7.5, -5.0, -2.5}) {
        for (int i = 0; i < 8; ++i) {
          tfx::LeftTurnTrack lt;
          lt.onset_y_m = y + 0.03 * i;
          tracks.push_back(tfx::left_turn_track(spec, lt, id++));
        }
      }
      tracks.push_back(tfx::straight_track(spec, 5.0, id++));
      fx::write_file(dir / "tracks" / ("vehicle_tracks_00" + std::to_string(file) + ".csv"),
                     tfx::tracks_csv(tracks, file == 0 ? "\n" : "\r\n"));
    }
  }
  ~Synthetic() { std::filesystem::remove_all(dir); }
};

TEST(CliAnalyzeCtp, WritesEveryOutputOnASyntheticIntersection) {
  const Synthetic s;
  const auto out = s.dir / "out";
  const Result r = run("analyze-ctp --map " + (s.dir / "map.osm").string() + " --tracks " + (s.dir / "tracks").string() +
                       " --out " + out.string() + " --bootstrap 100");
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* f : {"turn_points.csv", "clusters.json", "fig3.png", "fig3.svg"}) {
    EXPECT_TRUE(std::filesystem::exists(out / f)) << f;
  }
  const auto j = nlohmann::json::parse(read(out / "clusters.json"));
  ASSERT_EQ(j["movements"].size(), 1U);
  const auto& m = j["movements"][0];
  EXPECT_EQ(m["left_turns"], 48);
  EXPECT_NEAR(m["L_m"].get<double>(), 10.75, 0.01);
  ASSERT_EQ(m["clusters"].size(), 3U);
  for (std::size_t c = 0; c < 3; ++c) {
    const double expected = (std::array<double, 3>{-7.5, -5.0, -2.5}[c] + 0.105 + 9.0) / 10.75;
    // Sharp turns cross the yaw-rate threshold up to half a smoothing window (0.25 s, 1 m) early.
    EXPECT_NEAR(m["clusters"][c]["ratio"].get<double>(), expected, 0.06) << c;
    EXPECT_LE(m["clusters"][c]["ratio"].get<double>(), expected + 0.02) << c;
    EXPECT_EQ(m["clusters"][c]["size"], 16);
  }
  const std::string name = m["movement"].get<std::string>();
  std::string safe;
  for (char c : name) safe += c == '>' ? std::string("_to_") : std::string(1, c);
  const auto ratios_file = out / ("ratios_" + safe + ".yaml");
  ASSERT_TRUE(std::filesystem::exists(ratios_file)) << safe;
  // The parameter file is a valid planner file: `ctp paths` reads it (the default intersection
  // with the learnt ratios).
  const Result paths = run("paths --intersection " + ratios_file.string() + " --out " + (out / "paths").string());
  EXPECT_EQ(paths.status, 0) << paths.output;
  EXPECT_NE(read(out / "paths" / "intersection.yaml").find("ratios: [0.1"), std::string::npos);
  const std::string csv = read(out / "turn_points.csv");
  EXPECT_EQ(csv.rfind("file,track_id,movement,onset_x_m,onset_y_m,distance_m,ratio,", 0), 0U);
  EXPECT_NE(r.output.find("inside a lanelet (100.0 %)"), std::string::npos) << r.output;
}

TEST(CliAnalyzeCtp, BadInputExitsWithStatus2AndOneLine) {
  const Synthetic s;
  fx::write_file(
      s.dir / "bad.csv",
      "track_id,frame_id,timestamp_ms,agent_type,x,y,vx,vy,psi_rad,length,width\n1,1,100,car,1,2,0,zz,0,4,2\n");
  fx::write_file(s.dir / "bad.osm", "<osm><node id=\"1\" lat=\"0\"/></osm>");
  const struct {
    std::string map, tracks, extra;
    const char* expect;
  } cases[] = {
      {"map.osm", "bad.csv", "", "bad.csv:2: column 8 'vy': expected a finite number, got 'zz'"},
      {"bad.osm", "tracks", "", "bad.osm:1: <node id=\"1\">: attribute 'lon'"},
      {"map.osm", "nothing", "", "no such track file or directory"},
      {"map.osm", "tracks", " --k 0", "analysis.k"},
      {"map.osm", "tracks", " --feature colour", "--feature: expected position or ratio, got 'colour'"},
      {"map.osm", "tracks", " --signal yaw-rate", "--signal: expected yaw_rate or curvature, got 'yaw-rate'"},
  };
  for (const auto& c : cases) {
    const Result r = run("analyze-ctp --map " + (s.dir / c.map).string() + " --tracks " + (s.dir / c.tracks).string() +
                         " --out " + (s.dir / "o").string() + c.extra);
    EXPECT_EQ(r.status, 2) << c.expect << "\n" << r.output;
    EXPECT_NE(r.output.find(c.expect), std::string::npos) << r.output;
  }
}

TEST(CliAnalyzeCtp, RecordedMaScenario) {
  const std::filesystem::path root = ctp::testing::interaction_data_dir();
  if (const std::string why = ctp::testing::missing_interaction_data({"maps/DR_USA_Intersection_MA.osm"}); !why.empty()) GTEST_SKIP() << why;
  const auto out = fx::temp_dir("cli_ma");
  const Result r = run("analyze-ctp --map " + (root / "maps" / "DR_USA_Intersection_MA.osm").string() + " --tracks " +
                       (root / "recorded_trackfiles" / "DR_USA_Intersection_MA").string() + " --out " + out.string() +
                       " --bootstrap 100");
  ASSERT_EQ(r.status, 0) << r.output;
  const auto j = nlohmann::json::parse(read(out / "clusters.json"));
  EXPECT_GE(j["movements"].size(), 4U);
  EXPECT_GT(j["fraction_in_lanelet"].get<double>(), 0.95);
  EXPECT_TRUE(std::filesystem::exists(out / "fig3.png"));
  std::filesystem::remove_all(out);
}

// ---- ctp paths --map ----

std::size_t lines(const std::string& s) { return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n')); }

TEST(CliMapPaths, WritesEveryOutputForAMovementOfASyntheticMap) {
  const Synthetic s;
  const std::string map = (s.dir / "map.osm").string();
  const auto out = s.dir / "paths";
  // The synthetic crossing is small (L = 10.75 m): ctp3's radius 4.30 m needs a smaller minimum.
  // The paper's geometry (no transitions), whose radii the test checks.
  const Result r = run("paths --map " + map + " --movement 'N>W' --min-turn-radius 3 --transition 0 --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* f : {"paths.csv", "conflicts.csv", "zone.json", "paths.svg", "paths.png"}) {
    EXPECT_TRUE(std::filesystem::exists(out / f)) << f;
  }
  const auto z = nlohmann::json::parse(read(out / "zone.json"));
  EXPECT_EQ(z["movement"], "N>W");
  EXPECT_EQ(z["map"], map);
  EXPECT_NEAR(z["L_m"].get<double>(), 10.75, 0.01);
  ASSERT_EQ(z["ctps"].size(), 4U);  // the road-geometry path (ratio 0) first, by default
  for (std::size_t i = 0; i < 4; ++i) {
    const double ratio = std::array<double, 4>{0.0, 0.2, 0.4, 0.6}[i];
    EXPECT_NEAR(z["ctps"][i]["ratio"].get<double>(), ratio, 1e-12);
    EXPECT_NEAR(z["ctps"][i]["distance_m"].get<double>(), ratio * 10.75, 0.01);
    EXPECT_NEAR(z["ctps"][i]["radius_m"].get<double>(), (1.0 - ratio) * 10.75, 0.05);  // a right-angle turn
  }
  for (const char* p : {"A", "B", "C", "D", "E"}) EXPECT_EQ(z["points"][p].size(), 2U) << p;
  EXPECT_EQ(z["movements"].size(), 4U);
  ASSERT_EQ(z["routes"].size(), 3U);  // straight, left and right of the opposite approach
  EXPECT_EQ(z["parameters"]["min_turn_radius_m"], 3.0);
  EXPECT_FALSE(z["conflicts"].empty());
  const std::string csv = read(out / "paths.csv");
  EXPECT_EQ(csv.rfind("path,s_m,x_m,y_m,heading_rad,curvature_1pm\n", 0), 0U);
  for (const char* p : {"\nctp1,", "\nctp3,", "\nbaseline,", "\noncoming_"}) EXPECT_NE(csv.find(p), std::string::npos) << p;
  EXPECT_NE(read(out / "conflicts.csv").find("\nctp1,oncoming_"), std::string::npos);
  EXPECT_NE(r.output.find("left-turn movements:"), std::string::npos) << r.output;

  // Without --movement: the first movement listed; --ratios and a --paths file as for intersections
  // (this one without the road-geometry path: the ratios alone).
  fx::write_file(s.dir / "p.yaml", "paths:\n  min_turn_radius_m: 2.5\n  goal_beyond_exit_m: 12\n  road_geometry_path: false\n");
  const Result first = run("paths --map " + map + " --paths " + (s.dir / "p.yaml").string() +
                           " --ratios 0.1,0.5 --no-png --out " + (s.dir / "first").string());
  ASSERT_EQ(first.status, 0) << first.output;
  const auto f = nlohmann::json::parse(read(s.dir / "first" / "zone.json"));
  EXPECT_EQ(f["movement"], f["movements"][0]);
  EXPECT_EQ(f["ctps"].size(), 2U);
  EXPECT_EQ(f["parameters"]["goal_beyond_exit_m"], 12.0);
  EXPECT_EQ(f["parameters"]["min_turn_radius_m"], 2.5);
  EXPECT_FALSE(std::filesystem::exists(s.dir / "first" / "paths.png"));
}

TEST(CliMapPaths, BadMovementsAndImpossibleGeometryExitWithStatus2AndOneLine) {
  const Synthetic s;
  const std::string map = (s.dir / "map.osm").string();
  const std::string out = " --out " + (s.dir / "o").string();
  Result r = run("paths --map " + map + " --movement 'X>Y'" + out);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_EQ(lines(r.output), 1U) << r.output;
  EXPECT_NE(r.output.find("--movement: movement 'X>Y'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("expected one of: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("N>W"), std::string::npos) << r.output;
  // With the default minimum radius (4.5 m) ctp4 of the small crossing (the paper's ctp3: the
  // road-geometry path comes first) is too tight.
  r = run("paths --map " + map + " --movement 'N>W'" + out);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_EQ(lines(r.output), 1U) << r.output;
  for (const char* part : {"movement N>W", "ctp4: radius 4.3", "paths.min_turn_radius_m = 4.5", "--min-turn-radius"}) {
    EXPECT_NE(r.output.find(part), std::string::npos) << part << "\n" << r.output;
  }
  // The first candidate ends past a goal too close to the exit.
  r = run("paths --map " + map + " --movement 'N>W' --min-turn-radius 1 --goal-beyond-exit 0 --ratios 0.05,0.5" + out);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("past the goal"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--goal-beyond-exit"), std::string::npos) << r.output;
  // A T-junction without the opposite road still has its left turns (no oncoming routes).
  fx::FourWaySpec tee;
  tee.roads = {true, true, false, true};
  fx::write_file(s.dir / "tee.osm", fx::four_way_osm(tee));
  r = run("paths --map " + (s.dir / "tee.osm").string() + " --min-turn-radius 2" + out);
  EXPECT_EQ(r.status, 0) << r.output;
  // Flags and files.
  r = run("paths --map " + map + " --intersection " + std::string(CTP_SOURCE_DIR) + "/data/intersections/default.yaml" + out);
  EXPECT_EQ(r.status, 2) << r.output;
  r = run("paths --movement 'N>W'" + out);
  EXPECT_EQ(r.status, 2) << r.output;
  fx::write_file(s.dir / "bad.yaml", "paths:\n  min_turn_radius: 2\n");
  r = run("paths --map " + map + " --paths " + (s.dir / "bad.yaml").string() + out);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("bad.yaml:2"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("min_turn_radius_m"), std::string::npos) << r.output;
  r = run("paths --map " + map + " --movement 'N>W' --min-turn-radius -1" + out);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--min-turn-radius: paths.min_turn_radius_m = -1: expected in (0, 1000] m"), std::string::npos) << r.output;
  fx::FourWaySpec road;  // one straight road: no crossing lanelets
  road.roads = {true, false, true, false};
  fx::write_file(s.dir / "road.osm", fx::four_way_osm(road));
  r = run("paths --map " + (s.dir / "road.osm").string() + out);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("road.osm: no intersection found"), std::string::npos) << r.output;
}

// Every left-turn movement of the recorded MA map: with the default parameters either the paths
// or a one-line error naming the movement and the flags; with relaxed parameters the paths.
TEST(CliMapPaths, RecordedMaMovements) {
  if (const std::string why = ctp::testing::missing_interaction_data({"maps/DR_USA_Intersection_MA.osm"}); !why.empty()) GTEST_SKIP() << why;
  const std::filesystem::path map = ctp::testing::interaction_data_dir() / "maps" / "DR_USA_Intersection_MA.osm";
  const auto out = fx::temp_dir("cli_ma_paths");
  const Result r = run("paths --map " + map.string() + " --min-turn-radius 2 --goal-beyond-exit 15 --no-png --out " +
                       (out / "first").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const auto movements = nlohmann::json::parse(read(out / "first" / "zone.json"))["movements"];
  const ctp::maps::LaneletMap lanelets = ctp::maps::load_lanelet_map(map);
  EXPECT_GE(movements.size(), 4U);
  for (std::size_t i = 0; i < movements.size(); ++i) {
    const std::string name = movements[i].get<std::string>();
    const std::string dir = (out / std::to_string(i)).string();
    const Result d = run("paths --map " + map.string() + " --movement '" + name + "' --no-png --out " + dir);
    if (d.status != 0) {
      EXPECT_EQ(d.status, 2) << d.output;
      EXPECT_NE(d.output.find("movement " + name), std::string::npos) << d.output;
      EXPECT_NE(d.output.find("--min-turn-radius"), std::string::npos) << d.output;
    }
    const Result relaxed = run("paths --map " + map.string() + " --movement '" + name +
                               "' --min-turn-radius 2 --goal-beyond-exit 30 --out " + dir);
    ASSERT_EQ(relaxed.status, 0) << name << ": " << relaxed.output;
    const auto z = nlohmann::json::parse(read(std::filesystem::path(dir) / "zone.json"));
    EXPECT_EQ(z["ctps"].size(), 4U) << name;  // the road-geometry path and the three CTP paths
    EXPECT_GT(z["L_m"].get<double>(), 5.0) << name;
    EXPECT_LT(z["L_m"].get<double>(), 40.0) << name;
    EXPECT_FALSE(z["routes"].empty()) << name;
    EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(dir) / "paths.png")) << name;
    // The CTPs and the goal lie on the map's lanes.
    auto at = [](const nlohmann::json& p) { return ctp::geometry::Vec2{p[0].get<double>(), p[1].get<double>()}; };
    for (const auto& c : z["ctps"]) EXPECT_GE(lanelets.find_lanelet(at(c["position"])), 0) << name << " ctp" << c["index"];
    EXPECT_GE(lanelets.find_lanelet(at(z["goal"])), 0) << name << " goal";
  }
  std::filesystem::remove_all(out);
}

// `ctp simulate` on a scenario that names a map and a movement.
TEST(CliMapSimulate, WritesEveryOutputForAScenarioOnASyntheticMap) {
  const auto dir = fx::temp_dir("cli_map_simulate");
  fx::FourWaySpec spec;
  spec.box_half_m = 12.0;
  fx::write_file(dir / "map.osm", fx::four_way_osm(spec));
  fx::write_file(dir / "scenario.yaml", R"(name: on_a_map
intersection: {map: map.osm, movement: N>W}
ego: {distance_m: 15, speed_mps: 5}
oncoming:
  - {approach: north, intention: straight, distance_m: 25, speed_mps: 8}
run: {seed: 2}
)");
  const Result r = run("simulate " + (dir / "scenario.yaml").string() + " --iterations 200 --out " + (dir / "out").string());
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* f : {"steps.csv", "summary.json", "trajectory.png", "belief.png", "speed.png"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / "out" / f)) << f;
  }
  const auto j = nlohmann::json::parse(read(dir / "out" / "summary.json"));
  EXPECT_EQ(j["outcome"], "goal");
  EXPECT_FALSE(j["closer_than_safe_distance"].get<bool>());
  EXPECT_EQ(j["parameters"]["intersection"]["movement"], "N>W");
  // A movement the map does not have: status 2 and one line naming the file and field.
  fx::write_file(dir / "bad.yaml", "intersection: {map: map.osm, movement: N>E}\n");
  const Result bad = run("simulate " + (dir / "bad.yaml").string() + " --out " + (dir / "bad").string());
  EXPECT_EQ(bad.status, 2) << bad.output;
  EXPECT_NE(bad.output.find("bad.yaml:1:"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("expected one of"), std::string::npos) << bad.output;
  std::filesystem::remove_all(dir);
}

}  // namespace
