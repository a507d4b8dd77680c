#include "ctp/interaction/analysis.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "ctp/common/error.h"
#include "ctp/common/testing/error_message.h"
#include "ctp/interaction/ctp_analysis.h"
#include "ctp/interaction/test_fixtures.h"

namespace ctp::interaction {
namespace {

using maps::testing::FourWaySpec;

// Left turns from the south approach with onsets drawn around `onset_groups` (local y, metres),
// each jittered by up to +-jitter, plus straight tracks that must not count.
std::vector<Track> synthetic_tracks(const FourWaySpec& spec, const std::vector<double>& onset_groups, int per_group,
                                    double jitter, std::uint64_t seed) {
  std::vector<Track> tracks;
  Rng rng(seed);
  std::int64_t id = 1;
  for (double g : onset_groups) {
    for (int i = 0; i < per_group; ++i) {
      testing::LeftTurnTrack lt;
      lt.onset_y_m = g + jitter * (2.0 * rng.uniform() - 1.0);
      lt.speed_mps = 3.0 + rng.uniform();
      tracks.push_back(testing::left_turn_track(spec, lt, id++));
    }
  }
  for (int i = 0; i < 5; ++i) tracks.push_back(testing::straight_track(spec, 5.0, id++));
  return tracks;
}

class SyntheticCtp : public ::testing::TestWithParam<double> {};

TEST_P(SyntheticCtp, RecoversTheRatiosOfKnownOnsets) {
  FourWaySpec spec;
  spec.rotation_rad = GetParam();
  const maps::LaneletMap map = maps::parse_lanelet_map(maps::testing::four_way_osm(spec), "fourway.osm");
  // A on the stop line at local y = -9; C at y = +1.75 (the west exit lane's centre): L = 10.75 m.
  const std::vector<double> groups = {-7.5, -5.0, -2.5};
  const auto tracks = synthetic_tracks(spec, groups, 20, 0.2, 5);
  AnalysisParams p;
  p.bootstrap_samples = 200;
  const CtpAnalysis a = analyze_ctp(map, tracks, p);
  // Four left-turn movements exist in the map; only the one driven is analysed.
  EXPECT_EQ(a.map_turns.size(), 4U);
  ASSERT_EQ(a.movements.size(), 1U);
  const MovementResult& m = a.movements[0];
  EXPECT_EQ(m.left_turns, 60);
  EXPECT_EQ(m.onsets, 60);
  EXPECT_NEAR(m.frame.L_m, 10.75, 0.01);
  ASSERT_TRUE(m.clustered);
  ASSERT_EQ(m.clusters.size(), 3U);
  for (std::size_t c = 0; c < 3; ++c) {
    const double expected = (groups[c] + 9.0) / 10.75;
    EXPECT_NEAR(m.clusters[c].centre_ratio, expected, 0.04) << c;
    EXPECT_EQ(m.clusters[c].size, 20);
    EXPECT_LE(m.clusters[c].ci_low, m.clusters[c].centre_ratio);
    EXPECT_GE(m.clusters[c].ci_high, m.clusters[c].centre_ratio);
    EXPECT_LT(m.clusters[c].ci_high - m.clusters[c].ci_low, 0.05);
    EXPECT_LT(m.clusters[c].spread_ratio, 0.03);
  }
  EXPECT_EQ(m.best_k, 3);
  ASSERT_EQ(m.fits.size(), 6U);
  EXPECT_FALSE(m.fits[0].silhouette.has_value());
  EXPECT_GT(*m.fits[2].silhouette, 0.7);
  for (std::size_t i = 1; i < m.fits.size(); ++i) EXPECT_LE(m.fits[i].inertia, m.fits[i - 1].inertia + 1e-9);
  ASSERT_TRUE(m.spacing.has_value());
  EXPECT_EQ(m.spacing->verdict, SpacingVerdict::kEven);
  // Every onset's ratio: the distance along the approach over L.
  ASSERT_EQ(a.points.size(), 60U);
  for (const TurnPoint& tp : a.points) {
    EXPECT_NEAR(tp.ratio * 10.75, tp.distance_m, 1e-6);
    EXPECT_GE(tp.cluster, 0);
  }
  EXPECT_EQ(a.coverage.positions, a.coverage.inside);
}

INSTANTIATE_TEST_SUITE_P(Rotations, SyntheticCtp, ::testing::Values(0.0, 1.1));

TEST(SyntheticCtp, UnevenSpacingIsReportedAsSuch) {
  const FourWaySpec spec;
  const maps::LaneletMap map = maps::parse_lanelet_map(maps::testing::four_way_osm(spec), "fourway.osm");
  const auto tracks = synthetic_tracks(spec, {-8.0, -7.0, -2.0}, 20, 0.1, 9);
  AnalysisParams p;
  p.bootstrap_samples = 200;
  const CtpAnalysis a = analyze_ctp(map, tracks, p);
  ASSERT_EQ(a.movements.size(), 1U);
  ASSERT_TRUE(a.movements[0].spacing.has_value());
  EXPECT_EQ(a.movements[0].spacing->verdict, SpacingVerdict::kUneven);
  EXPECT_NE(a.movements[0].summary.find("not evenly spaced"), std::string::npos) << a.movements[0].summary;
}

TEST(SyntheticCtp, TooFewOnsetsAreNotClustered) {
  const FourWaySpec spec;
  const maps::LaneletMap map = maps::parse_lanelet_map(maps::testing::four_way_osm(spec), "fourway.osm");
  const auto tracks = synthetic_tracks(spec, {-5.0}, 4, 0.1, 2);
  const CtpAnalysis a = analyze_ctp(map, tracks, AnalysisParams{});
  ASSERT_EQ(a.movements.size(), 1U);
  EXPECT_FALSE(a.movements[0].clustered);
  EXPECT_NE(a.movements[0].summary.find("too few"), std::string::npos);
}

TEST(SyntheticCtp, OutputFiles) {
  const FourWaySpec spec;
  const maps::LaneletMap map = maps::parse_lanelet_map(maps::testing::four_way_osm(spec), "fourway.osm");
  const auto tracks = synthetic_tracks(spec, {-7.5, -5.0, -2.5}, 12, 0.2, 3);
  AnalysisParams p;
  p.bootstrap_samples = 50;
  const CtpAnalysis a = analyze_ctp(map, tracks, p);
  const auto dir = maps::testing::temp_dir("analysis_out");
  write_turn_points_csv((dir / "turn_points.csv").string(), a.points);
  write_clusters_json((dir / "clusters.json").string(), a, p, "fourway.osm", {"synthetic"});
  std::ifstream csv(dir / "turn_points.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "file,track_id,movement,onset_x_m,onset_y_m,distance_m,ratio,time_s,peak_yaw_rate_radps,cluster");
  int rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, 36);
  std::ifstream js(dir / "clusters.json");
  const auto j = nlohmann::json::parse(js);
  ASSERT_EQ(j["movements"].size(), 1U);
  EXPECT_NEAR(j["movements"][0]["L_m"].get<double>(), 10.75, 0.01);
  EXPECT_EQ(j["movements"][0]["clusters"].size(), 3U);
  EXPECT_EQ(j["movements"][0]["fit_per_k"].size(), 6U);
  EXPECT_TRUE(j["movements"][0]["fit_per_k"][0]["silhouette"].is_null());
  std::string why;
  ASSERT_TRUE(write_ratio_params((dir / "ratios.yaml").string(), a.movements[0], &why)) << why;
  std::ifstream y(dir / "ratios.yaml");
  std::stringstream ss;
  ss << y.rdbuf();
  EXPECT_NE(ss.str().find("paths:\n  ratios: [0.1"), std::string::npos) << ss.str();
  MovementResult bad = a.movements[0];
  bad.clusters[0].centre_ratio = -0.1;
  EXPECT_FALSE(write_ratio_params((dir / "bad.yaml").string(), bad, &why));
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.yaml"));
  std::filesystem::remove_all(dir);
}

TEST(AnalysisParams, ValidateNamesTheField) {
  AnalysisParams p;
  p.k_max = 2;
  try {
    p.validate();
    FAIL();
  } catch (const InvalidInputError& e) {
    EXPECT_NE(std::string(e.what()).find("analysis.k_max"), std::string::npos);
  }
  p = {};
  p.confidence = 1.5;
  EXPECT_THROW(p.validate(), InvalidInputError);
  // The value given is the one reported (k above k_max once blamed k_max's 6), and the work is bounded.
  const auto message = [](const AnalysisParams& q) { return ctp::testing::error_message([&] { q.validate(); }); };
  p = {};
  p.k = 1000000;
  EXPECT_EQ(message(p), "analysis.k: expected an integer from 1 to 20, got 1000000");
  p = {};
  p.bootstrap_samples = 2147483647;
  EXPECT_EQ(message(p), "analysis.bootstrap_samples: expected an integer from 0 to 100000, got 2147483647");
  p = {};
  p.restarts = 1001;
  EXPECT_EQ(message(p), "analysis.restarts: expected an integer from 1 to 1000, got 1001");
}

}  // namespace
}  // namespace ctp::interaction
