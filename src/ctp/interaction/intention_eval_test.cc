#include "ctp/interaction/intention_eval.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numeric>
#include <random>

#include "ctp/common/testing/interaction_data.h"
#include "ctp/interaction/test_fixtures.h"
#include "ctp/maps/test_fixtures.h"

namespace ctp::interaction {
namespace {

constexpr std::size_t kLeft = static_cast<std::size_t>(intersection::Intention::left);
constexpr std::size_t kRight = static_cast<std::size_t>(intersection::Intention::right);
constexpr std::size_t kStraight = static_cast<std::size_t>(intersection::Intention::straight);
constexpr auto kF = static_cast<std::size_t>(Predictor::filter);
constexpr auto kN = static_cast<std::size_t>(Predictor::nearest);

/// A vehicle driven along `route` at 10 Hz from s0 to s1, its speed falling at `decel_mps2` from
/// `v0_mps` to `v_min_mps`; exact positions, velocities and headings.
Track along_route(const geometry::Path& route, double s0, double s1, double v0_mps, double decel_mps2, double v_min_mps) {
  Track t;
  t.file = "synthetic";
  t.track_id = 7;
  t.agent_type = "car";
  t.length_m = 4.5;
  t.width_m = 1.8;
  double s = s0, v = v0_mps;
  for (std::int64_t k = 0; s <= s1; ++k) {
    TrackSample x;
    x.frame_id = k + 1;
    x.timestamp_ms = 100 * (k + 1);
    x.position = route.point_at(s);
    x.psi_rad = route.heading_at(s);
    x.velocity = geometry::unit(x.psi_rad) * v;
    t.samples.push_back(x);
    s += v * kTrackDt_s;
    v = std::max(v_min_mps, v - decel_mps2 * kTrackDt_s);
  }
  return t;
}

std::size_t first_sample_past(const Track& t, const geometry::Path& route, double s_m) {
  for (std::size_t j = 0; j < t.samples.size(); ++j) {
    if (route.to_frenet(t.samples[j].position).s_m >= s_m) return j;
  }
  return t.samples.size() - 1;
}

double sum(const IntentionProbs& p) { return std::accumulate(p.begin(), p.end(), 0.0); }

TEST(IntentionEval, ARightTurnerDeceleratingRaisesTheFiltersRight) {
  const intersection::Intersection x{intersection::IntersectionSpec{}};
  const scene::Scene base(x, scene::PathFamily::baseline);
  scene::Scene probe = base;
  const geometry::Path route = probe.other(probe.add_vehicle(intersection::Arm::north, 0)).routes[kRight];
  const Track t = along_route(route, -40.0, 14.0, 10.0, 1.5, 3.0);
  std::string why;
  const auto snaps = observe_track(base, intersection::Arm::north, t, first_sample_past(t, route, -1.0), t.samples.size() - 1, {}, {}, &why);
  ASSERT_TRUE(snaps) << why;
  ASSERT_GT(snaps->size(), 8U);
  // Before the stop line every route agrees: the filter stays at the planner's (uniform) prior.
  EXPECT_NEAR(snaps->front().distance_m, 40.0, 1.0);
  EXPECT_NEAR(snaps->front().p[kF][kRight], 1.0 / 3.0, 0.02);
  const auto line = snapshot_at(*snaps, {CheckpointAxis::distance, 0.0});
  ASSERT_TRUE(line);
  EXPECT_NEAR(snaps->at(*line).time_to_line_s, 0.0, 0.5);
  EXPECT_GT(snaps->back().p[kF][kRight], 0.9);
  EXPECT_GT(snaps->back().p[kF][kRight], snaps->at(*line).p[kF][kRight]);
  EXPECT_EQ(top_credit(snaps->back().p[kN], {true, true, true}, static_cast<int>(kRight)), 1.0);
  for (const IntentionSnapshot& s : *snaps) {
    EXPECT_NEAR(sum(s.p[kF]), 1.0, 1e-9);
    EXPECT_NEAR(sum(s.p[kN]), 1.0, 1e-9);
  }
  // Time before the line falls with every observation, by the observation period.
  for (std::size_t k = 1; k < snaps->size(); ++k) EXPECT_NEAR((*snaps)[k - 1].time_to_line_s - (*snaps)[k].time_to_line_s, 0.5, 1e-9);
}

TEST(IntentionEval, ATrackFirstSeenPastItsStopLineIsLeftOut) {
  const intersection::Intersection x{intersection::IntersectionSpec{}};
  const scene::Scene base(x, scene::PathFamily::baseline);
  scene::Scene probe = base;
  const geometry::Path route = probe.other(probe.add_vehicle(intersection::Arm::north, 0)).routes[kStraight];
  const Track t = along_route(route, 2.0, 20.0, 8.0, 0.0, 8.0);
  std::string why;
  EXPECT_FALSE(observe_track(base, intersection::Arm::north, t, 0, t.samples.size() - 1, {}, {}, &why));
  EXPECT_EQ(why, "first seen past its stop line");
}

TEST(IntentionEval, NearestRouteFollowsLateralOffsetAndHeading) {
  const intersection::Intersection x{intersection::IntersectionSpec{}};
  scene::Scene scene(x, scene::PathFamily::baseline);
  const scene::OtherVehicle& v = scene.other(scene.add_vehicle(intersection::Arm::north, 0));
  const IntentionEvalParams p;
  for (std::size_t k = 0; k < 3; ++k) {
    const geometry::Path& r = v.routes[k];
    const IntentionProbs q = nearest_route_probs(v, r.point_at(9.0), r.heading_at(9.0), p, 1e-4);
    EXPECT_EQ(top_credit(q, v.possible, static_cast<int>(k)), 1.0) << k;
    EXPECT_NEAR(sum(q), 1.0, 1e-12);
  }
  // On the shared approach all routes are equally near: a three-way tie.
  const IntentionProbs q = nearest_route_probs(v, v.routes[1].point_at(-10.0), v.routes[1].heading_at(-10.0), p, 1e-4);
  for (double pk : q) EXPECT_NEAR(pk, 1.0 / 3.0, 1e-6);
  EXPECT_NEAR(top_credit(q, v.possible, 0), 1.0 / 3.0, 1e-12);
}

TEST(IntentionEval, TopCreditSharesTiesAndIgnoresImpossibleExits) {
  EXPECT_EQ(top_credit({0.2, 0.5, 0.3}, {true, true, true}, 1), 1.0);
  EXPECT_EQ(top_credit({0.2, 0.5, 0.3}, {true, true, true}, 2), 0.0);
  EXPECT_EQ(top_credit({0.4, 0.4, 0.2}, {true, true, true}, 0), 0.5);
  EXPECT_EQ(top_credit({0.0, 0.5, 0.5}, {false, true, true}, 2), 0.5);
  EXPECT_NEAR(top_credit({1.0 / 3, 1.0 / 3, 1.0 / 3}, {true, true, true}, 2), 1.0 / 3.0, 1e-12);
}

TEST(IntentionEval, ReliabilityBinsCountEveryPossibleExitOnce) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<Outcome> o;
    int expected = 0;
    int truths = 0;
    const int n = 1 + static_cast<int>(u(rng) * 40);
    for (int i = 0; i < n; ++i) {
      Outcome x;
      x.possible = {u(rng) < 0.8, true, u(rng) < 0.8};
      double s = 0.0;
      for (std::size_t k = 0; k < 3; ++k) {
        x.p[k] = x.possible[k] ? u(rng) : 0.0;
        s += x.p[k];
      }
      for (double& pk : x.p) pk /= s;
      x.truth = 1;
      expected += x.possible[0] + x.possible[1] + x.possible[2];
      ++truths;
      o.push_back(x);
    }
    const int bins = 1 + trial % 12;
    const auto r = reliability_bins(o, bins);
    ASSERT_EQ(r.size(), static_cast<std::size_t>(bins));
    int count = 0;
    double hits = 0.0;
    for (const ReliabilityBin& b : r) {
      count += b.count;
      hits += b.frequency * b.count;
      if (b.count == 0) continue;
      EXPECT_GE(b.mean_p, b.p_lo - 1e-12);
      EXPECT_LE(b.mean_p, b.p_hi + 1e-12);
    }
    EXPECT_EQ(count, expected);
    EXPECT_NEAR(hits, truths, 1e-9);  // every outcome has exactly one true exit
    const double ece = calibration_error(r);
    EXPECT_GE(ece, 0.0);
    EXPECT_LE(ece, 1.0);
  }
  // Certain and right: perfectly calibrated.
  const std::vector<Outcome> sure{{{0.0, 1.0, 0.0}, {true, true, true}, 1}, {{1.0, 0.0, 0.0}, {true, true, true}, 0}};
  EXPECT_EQ(calibration_error(reliability_bins(sure, 10)), 0.0);
}

TEST(IntentionEval, CheckpointsTakeTheFirstObservationThatReachesThem) {
  std::vector<IntentionSnapshot> s(4);
  const double d[] = {12.0, 6.0, 0.5, -3.0};
  for (std::size_t k = 0; k < 4; ++k) {
    s[k].distance_m = d[k];
    s[k].time_to_line_s = 1.5 - 0.5 * static_cast<double>(k);
  }
  EXPECT_EQ(snapshot_at(s, {CheckpointAxis::distance, 10.0}), 1U);
  EXPECT_EQ(snapshot_at(s, {CheckpointAxis::distance, 0.0}), 3U);
  EXPECT_EQ(snapshot_at(s, {CheckpointAxis::distance, 12.0}), 0U);
  EXPECT_FALSE(snapshot_at(s, {CheckpointAxis::distance, 20.0}));   // first seen nearer than that
  EXPECT_FALSE(snapshot_at(s, {CheckpointAxis::distance, -5.0}));   // never got that far
  EXPECT_EQ(snapshot_at(s, {CheckpointAxis::time, 0.0}), 3U);
  EXPECT_FALSE(snapshot_at(s, {CheckpointAxis::time, 2.0}));
}

TEST(IntentionEval, OnASyntheticMapEveryVehicleIsObservedOnceAndResolvedPastTheLine) {
  const maps::testing::FourWaySpec spec;
  const auto dir = maps::testing::temp_dir("ctp_intentions");
  maps::testing::write_file(dir / "map.osm", maps::testing::four_way_osm(spec));
  const maps::LaneletMap map = maps::load_lanelet_map(dir / "map.osm");
  std::vector<Track> tracks;
  for (int i = 0; i < 3; ++i) {
    testing::LeftTurnTrack lt;
    lt.speed_mps = 4.0 + i;
    tracks.push_back(testing::left_turn_track(spec, lt, 1 + i));
    tracks.push_back(testing::straight_track(spec, 5.0 + i, 10 + i));
  }
  const IntentionEvaluation e = evaluate_intentions(map, tracks, {}, {});
  std::string left_out;
  for (const auto& [why, n] : e.skipped) left_out += why + ": " + std::to_string(n) + "; ";
  for (const std::string& n : e.notes) left_out += n + "; ";
  ASSERT_EQ(e.vehicles.size(), tracks.size()) << left_out;
  int left = 0;
  for (const EvaluatedVehicle& v : e.vehicles) {
    EXPECT_TRUE(v.passage == "N>W" || v.passage == "N>N") << v.passage;
    EXPECT_EQ(v.truth, v.passage == "N>W" ? 0 : 1);
    left += v.truth == 0;
    // The prior: the recorded frequencies (3 of 6 each) plus one.
    EXPECT_NEAR(v.snapshots.front().p[static_cast<std::size_t>(Predictor::prior)][static_cast<std::size_t>(v.truth)], 4.0 / 9.0, 1e-9);
  }
  EXPECT_EQ(left, 3);
  // Each of the four approaches is the oncoming arm of one left turn; each vehicle is observed once.
  ASSERT_EQ(e.approaches.size(), 4U);
  for (const ApproachSite& a : e.approaches) EXPECT_TRUE(a.oncoming) << a.approach;
  const auto it = std::find_if(e.approaches.begin(), e.approaches.end(), [](const ApproachSite& a) { return a.approach == "N"; });
  ASSERT_NE(it, e.approaches.end());
  EXPECT_TRUE(it->oncoming);
  EXPECT_EQ(it->vehicles, 6);
  for (const CheckpointScore& s : e.scores) {
    if (s.checkpoint.axis != CheckpointAxis::distance || s.checkpoint.at != -10.0) continue;
    EXPECT_EQ(s.vehicles, 6);
    EXPECT_EQ(s.score[kF].accuracy, 1.0);
    EXPECT_LT(s.score[kF].log_loss, 0.1);
    EXPECT_NEAR(s.score[static_cast<std::size_t>(Predictor::prior)].accuracy, 0.5, 1e-12);
  }
  write_intentions_csv((dir / "intentions.csv").string(), e, tracks);
  EXPECT_TRUE(std::filesystem::exists(dir / "intentions.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir / "intentions.csv.tmp"));
  const std::string md = intentions_summary_md(e, {}, {}, "map.osm");
  EXPECT_NE(md.find("Target"), std::string::npos);
  std::filesystem::remove_all(dir);
}

// A straight-going driver in the outer lane of a two-lane road: on the site's routes (every route
// from the inner lane's stop line) the filter takes it for a right-turner by its stop line; on the
// routes of its own lane it has ruled out the left turn (made from the inner lane only) and holds
// it going straight.
TEST(IntentionEval, LaneRoutesTellTheOuterLanesDriverDoesNotTurnLeft) {
  maps::testing::FourWaySpec spec;
  spec.lanes = 2;
  const auto dir = maps::testing::temp_dir("ctp_intentions_lanes");
  maps::testing::write_file(dir / "map.osm", maps::testing::four_way_osm(spec));
  const maps::LaneletMap map = maps::load_lanelet_map(dir / "map.osm");
  std::filesystem::remove_all(dir);
  const std::vector<Track> tracks{testing::straight_track(spec, 6.0, 1, 1)};
  const Checkpoint line{CheckpointAxis::distance, 0.0};
  std::array<IntentionProbs, 2> at_line{};
  for (const RouteSource routes : {RouteSource::site, RouteSource::lane}) {
    IntentionEvalParams p;
    p.routes = routes;
    const IntentionEvaluation e = evaluate_intentions(map, tracks, {}, p);
    ASSERT_EQ(e.vehicles.size(), 1U);
    const EvaluatedVehicle& v = e.vehicles[0];
    EXPECT_EQ(v.passage, "N>N");
    const auto k = snapshot_at(v.snapshots, line);
    ASSERT_TRUE(k.has_value());
    at_line[static_cast<std::size_t>(routes)] = v.snapshots[*k].p[kF];
    const auto it = std::find_if(e.approaches.begin(), e.approaches.end(), [](const ApproachSite& a) { return a.approach == "N"; });
    ASSERT_NE(it, e.approaches.end());
    EXPECT_EQ(it->routes.size(), routes == RouteSource::site ? 1U : 2U);  // one set of routes per entry lane
  }
  const IntentionProbs& site = at_line[static_cast<std::size_t>(RouteSource::site)];
  const IntentionProbs& lane = at_line[static_cast<std::size_t>(RouteSource::lane)];
  EXPECT_LT(site[kStraight], 0.5) << site[kLeft] << " " << site[kStraight] << " " << site[kRight];
  EXPECT_LT(lane[kLeft], 0.01) << lane[kLeft] << " " << lane[kStraight] << " " << lane[kRight];
  EXPECT_GT(lane[kStraight], 0.9) << lane[kLeft] << " " << lane[kStraight] << " " << lane[kRight];
}

TEST(IntentionEval, TheFiltersPriorWeightsAreItsBeliefBeforeAnyEvidence) {
  const maps::testing::FourWaySpec spec;
  const auto dir = maps::testing::temp_dir("ctp_intentions_prior");
  maps::testing::write_file(dir / "map.osm", maps::testing::four_way_osm(spec));
  const maps::LaneletMap map = maps::load_lanelet_map(dir / "map.osm");
  std::filesystem::remove_all(dir);
  IntentionEvalParams p;
  p.filter_prior_left = 1.0;
  p.filter_prior_straight = 6.0;
  p.filter_prior_right = 3.0;
  const IntentionEvaluation e = evaluate_intentions(map, {testing::straight_track(spec, 6.0, 1)}, {}, p);
  ASSERT_EQ(e.vehicles.size(), 1U);
  const IntentionProbs& first = e.vehicles[0].snapshots.front().p[kF];
  EXPECT_NEAR(first[kLeft], 0.1, 1e-9);
  EXPECT_NEAR(first[kStraight], 0.6, 1e-9);
  EXPECT_NEAR(first[kRight], 0.3, 1e-9);
}

TEST(IntentionEval, BadParametersNameTheField) {
  IntentionEvalParams p;
  p.observe_step_s = 0.0;
  try {
    p.validate();
    FAIL() << "accepted observe_step_s = 0";
  } catch (const InvalidInputError& e) {
    EXPECT_NE(std::string(e.what()).find("intentions.observe_step_s"), std::string::npos) << e.what();
  }
}

// One recorded file of each intersection (cheap). Before the stop line the site's routes of an arm
// share one entry pose, so the filter holds the planner's uniform prior (chance accuracy); 10 m
// past the line it reads the exit better than chance (the full figures: docs/interaction.md).
TEST(IntentionEvalEndToEnd, OneFileOfMAAndOfEP0) {
  const auto root = ctp::testing::interaction_data_dir();
  for (const std::string name : {"DR_USA_Intersection_MA", "DR_USA_Intersection_EP0"}) {
    const std::filesystem::path map_file = "maps/" + name + ".osm", track_file = "recorded_trackfiles/" + name + "/vehicle_tracks_000.csv";
    if (const std::string why = ctp::testing::missing_interaction_data({map_file, track_file}); !why.empty()) GTEST_SKIP() << why;
    const maps::LaneletMap map = maps::load_lanelet_map(root / map_file);
    const std::vector<Track> tracks = load_track_file(root / track_file);
    const IntentionEvaluation e = evaluate_intentions(map, tracks, {}, {});
    EXPECT_GT(e.vehicles.size(), 30U) << name;
    int checked = 0;
    for (const CheckpointScore& s : e.scores) {
      if (s.checkpoint.axis != CheckpointAxis::distance || s.vehicles == 0) continue;
      const PredictorScore& f = s.score[kF];
      if (s.checkpoint.at == 10.0) {
        ++checked;
        EXPECT_LT(f.calibration_error, 1e-6) << name << ": the filter moved off its prior before the line";
        EXPECT_GT(s.score[static_cast<std::size_t>(Predictor::prior)].accuracy, f.accuracy) << name;
      }
      if (s.checkpoint.at == -10.0) {
        ++checked;
        EXPECT_GT(s.vehicles, 20) << name;
        EXPECT_GT(f.accuracy, 0.55) << name;
      }
    }
    EXPECT_EQ(checked, 2) << name;
  }
}

}  // namespace
}  // namespace ctp::interaction
