// End-to-end tests of `ctp intentions` on a synthetic map and tracks the test writes itself.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "cli_test_util.h"
#include "ctp/interaction/test_fixtures.h"

namespace {

namespace fx = ctp::maps::testing;
namespace tfx = ctp::interaction::testing;
using ctp::clitest::read;
using ctp::clitest::Result;
using ctp::clitest::run;

struct Synthetic {
  std::filesystem::path dir;
  Synthetic() : dir(fx::temp_dir("cli_intentions")) {
    fx::FourWaySpec spec;
    spec.rotation_rad = 0.3;
    fx::write_file(dir / "map.osm", fx::four_way_osm(spec));
    std::vector<ctp::interaction::Track> tracks;
    for (int i = 0; i < 4; ++i) {
      tracks.push_back(tfx::left_turn_track(spec, {.speed_mps = 4.0 + i}, 1 + i));
      tracks.push_back(tfx::straight_track(spec, 5.0 + i, 10 + i));
    }
    fx::write_file(dir / "vehicle_tracks_000.csv", tfx::tracks_csv(tracks));
  }
  ~Synthetic() { std::filesystem::remove_all(dir); }
};

TEST(CliIntentions, WritesItsFilesAndTheTargetsVerdict) {
  const Synthetic s;
  const auto out = s.dir / "out";
  const Result r = run("intentions --map " + (s.dir / "map.osm").string() + " --tracks " + s.dir.string() + " --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* f : {"intentions.csv", "scores.csv", "summary.md", "params.json", "intentions.png", "intentions.svg",
                        "intentions_time.png", "reliability.png", "routes.png"}) {
    EXPECT_TRUE(std::filesystem::exists(out / f)) << f;
  }
  const std::string md = read(out / "summary.md");
  EXPECT_NE(md.find("8 vehicles observed"), std::string::npos) << md;
  EXPECT_NE(md.find("(missed)"), std::string::npos) << md;  // before the line the filter cannot tell: chance
  const std::string csv = read(out / "intentions.csv");
  EXPECT_EQ(csv.rfind("file,track_id,movement,arm,passage,truth,axis,at,", 0), 0U);
  EXPECT_NE(read(out / "params.json").find("\"lateral_sigma_m\""), std::string::npos);
}

TEST(CliIntentions, RefusesBadValuesWithStatus2) {
  const Synthetic s;
  const std::string base = "intentions --map " + (s.dir / "map.osm").string() + " --tracks " + s.dir.string() + " --out " +
                           (s.dir / "out").string();
  for (const char* bad : {" --lateral-sigma 0", " --switch-prob nan", " --routes lanes", " --observe-step -1", " --filter-prior 1,2",
                          " --filter-prior 0,1,1"}) {
    const Result r = run(base + bad);
    EXPECT_EQ(r.status, 2) << bad << ": " << r.output;
  }
  const Result missing = run("intentions --map " + (s.dir / "nope.osm").string() + " --tracks " + s.dir.string() + " --out x");
  EXPECT_EQ(missing.status, 2) << missing.output;
}

}  // namespace
