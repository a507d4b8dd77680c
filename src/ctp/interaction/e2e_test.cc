// End-to-end run on the recorded INTERACTION data where it is present (never copied into the
// repository): ../shared/data/interaction_trajgen next to the source tree, or $CTP_DATA_DIR.

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>

#include "ctp/common/testing/interaction_data.h"
#include "ctp/interaction/ctp_analysis.h"

namespace ctp::interaction {
namespace {

TEST(EndToEnd, DR_USA_Intersection_MA) {
  if (const std::string why = ctp::testing::missing_interaction_data({"maps/DR_USA_Intersection_MA.osm", "recorded_trackfiles/DR_USA_Intersection_MA"});
      !why.empty()) {
    GTEST_SKIP() << why;
  }
  const auto root = ctp::testing::interaction_data_dir();
  const auto map_file = root / "maps" / "DR_USA_Intersection_MA.osm";
  const auto tracks_dir = root / "recorded_trackfiles" / "DR_USA_Intersection_MA";
  const auto t0 = std::chrono::steady_clock::now();
  const maps::LaneletMap map = maps::load_lanelet_map(map_file);
  const auto tracks = load_tracks({tracks_dir});
  AnalysisParams p;
  p.bootstrap_samples = 200;
  const CtpAnalysis a = analyze_ctp(map, tracks, p);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(expand_track_paths({tracks_dir}).size(), 22U);
  EXPECT_GT(tracks.size(), 2900U);
  // The projection: nearly every recorded position lies on a lanelet (a flat lat/lon scaling or a
  // wrong origin puts metres of offset in and drops this well below 90 %).
  EXPECT_GT(a.coverage.fraction(), 0.95);
  // An all-way stop with four approaches and four exits, and four left-turn movements.
  ASSERT_FALSE(a.junctions.empty());
  EXPECT_EQ(a.junctions[0].approaches.size(), 4U);
  EXPECT_EQ(a.junctions[0].exits.size(), 4U);
  EXPECT_EQ(a.junctions[0].control, "all_way_stop");
  int left = 0;
  int analysed = 0;
  for (const MovementResult& m : a.movements) {
    if (m.junction != 0) continue;
    ++analysed;
    left += m.left_turns;
    EXPECT_GT(m.left_turns, 50) << m.name;
    EXPECT_GT(m.frame.L_m, 5.0) << m.name;
    EXPECT_LT(m.frame.L_m, 50.0) << m.name;
    ASSERT_TRUE(m.clustered) << m.name;
    EXPECT_GE(m.onsets, m.left_turns * 8 / 10) << m.name;
    for (const ClusterStat& c : m.clusters) {
      EXPECT_GT(c.centre_ratio, -0.5) << m.name;
      EXPECT_LT(c.centre_ratio, 1.0) << m.name;
      EXPECT_LE(c.ci_low, c.ci_high) << m.name;
    }
  }
  EXPECT_EQ(analysed, 4);
  // SOURCES.md estimates about 676 left turns from heading changes alone.
  EXPECT_GT(left, 600);
  EXPECT_LT(left, 720);
  // Seconds, not minutes (generous: sanitizer builds run several times slower).
  EXPECT_LT(seconds, 120.0) << "the whole scenario should take seconds";
  RecordProperty("seconds", std::to_string(seconds));
}

}  // namespace
}  // namespace ctp::interaction
