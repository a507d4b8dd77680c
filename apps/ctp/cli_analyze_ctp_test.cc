// End-to-end tests of `ctp analyze-ctp` on synthetic maps and tracks the test writes itself, and
// on the recorded MA scenario where the data is present.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "ctp/interaction/test_fixtures.h"

namespace {

namespace fx = ctp::interaction::testing;

struct Result {
  int status = -1;
  std::string output;
};

Result run(const std::string& args) {
  const std::string cmd = std::string(CTP_BINARY) + " " + args + " 2>&1";
  Result r;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), buf.size(), p) != nullptr) r.output += buf.data();
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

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
          fx::LeftTurnTrack lt;
          lt.onset_y_m = y + 0.03 * i;
          tracks.push_back(fx::left_turn_track(spec, lt, id++));
        }
      }
      tracks.push_back(fx::straight_track(spec, 5.0, id++));
      fx::write_file(dir / "tracks" / ("vehicle_tracks_00" + std::to_string(file) + ".csv"),
                     fx::tracks_csv(tracks, file == 0 ? "\n" : "\r\n"));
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
  fx::write_file(s.dir / "bad.csv",
                 "track_id,frame_id,timestamp_ms,agent_type,x,y,vx,vy,psi_rad,length,width\n1,1,100,car,1,2,0,zz,0,4,2\n");
  Result r = run("analyze-ctp --map " + (s.dir / "map.osm").string() + " --tracks " + (s.dir / "bad.csv").string() +
                 " --out " + (s.dir / "o").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("bad.csv:2: column 8 'vy': expected a finite number, got 'zz'"), std::string::npos) << r.output;
  fx::write_file(s.dir / "bad.osm", "<osm><node id=\"1\" lat=\"0\"/></osm>");
  r = run("analyze-ctp --map " + (s.dir / "bad.osm").string() + " --tracks " + (s.dir / "tracks").string() + " --out " +
          (s.dir / "o").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("bad.osm:1: <node id=\"1\">: attribute 'lon'"), std::string::npos) << r.output;
  r = run("analyze-ctp --map " + (s.dir / "map.osm").string() + " --tracks " + (s.dir / "nothing").string() + " --out " +
          (s.dir / "o").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("no such track file or directory"), std::string::npos) << r.output;
  r = run("analyze-ctp --map " + (s.dir / "map.osm").string() + " --tracks " + (s.dir / "tracks").string() + " --out " +
          (s.dir / "o").string() + " --k 0");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("analysis.k"), std::string::npos) << r.output;
  r = run("analyze-ctp --map " + (s.dir / "map.osm").string() + " --tracks " + (s.dir / "tracks").string() + " --out " +
          (s.dir / "o").string() + " --feature colour");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--feature colour: expected 'position' or 'ratio'"), std::string::npos) << r.output;
}

TEST(CliAnalyzeCtp, RecordedMaScenario) {
  std::filesystem::path root = std::filesystem::path(CTP_SOURCE_DIR) / ".." / "shared" / "data";
  if (const char* d = std::getenv("CTP_DATA_DIR"); d != nullptr && *d != '\0') root = d;
  root /= "interaction_trajgen";
  if (!std::filesystem::exists(root / "maps" / "DR_USA_Intersection_MA.osm")) {
    GTEST_SKIP() << "recorded data not found at " << root.string() << " (set CTP_DATA_DIR)";
  }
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

}  // namespace
