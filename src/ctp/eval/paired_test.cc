// The paired comparison against the baseline path, on constructed rows.
#include "ctp/eval/paired.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "ctp/common/error.h"

namespace ctp::eval {
namespace {

EpisodeRow row(std::size_t sc, const std::string& planner, sim::Outcome outcome, std::optional<double> ttp) {
  EpisodeRow r;
  r.episode = sc * 2 + (planner == "ours" ? 0 : 1);
  r.scenario = sc;
  r.planner = planner;
  r.kind = "pomdp";
  r.intersection = "default";
  r.oncoming = 1 + static_cast<int>(sc % 2);
  r.intention = sc % 3 == 0 ? "straight" : "left";
  r.speed_mps = 4.0 + 2.0 * static_cast<double>(sc % 2);
  r.gap_m = 20.0;
  r.metrics.outcome = outcome;
  r.metrics.time_to_pass_s = ttp;
  return r;
}

const Twin kTwin{"ours", "base", "baseline"};
constexpr auto kGoal = sim::Outcome::goal;

TEST(Paired, PairsByScenarioAndCountsWinsTiesAndLosses) {
  // Scenario: ours, baseline. Differences -1.0 (win), +0.05 (tie), +0.5 (loss), -0.2 (win);
  // scenario 4: ours collides; scenario 5: only ours ran.
  std::vector<EpisodeRow> rows = {row(0, "ours", kGoal, 6.0), row(0, "base", kGoal, 7.0),  row(1, "ours", kGoal, 7.05),
                                  row(1, "base", kGoal, 7.0), row(2, "ours", kGoal, 8.0),  row(2, "base", kGoal, 7.5),
                                  row(3, "ours", kGoal, 6.8), row(3, "base", kGoal, 7.0),  row(4, "ours", sim::Outcome::collision, 3.0),
                                  row(4, "base", kGoal, 7.0), row(5, "ours", kGoal, 1.0),  row(3, "other", kGoal, 1.0)};
  std::reverse(rows.begin(), rows.end());  // the order of the rows does not matter, the scenario index does
  const PairedComparison c = pair_twins(rows, {kTwin}).at(0).all;
  EXPECT_EQ(c.scenarios, 5u);
  EXPECT_EQ(c.pairs, 4u);
  EXPECT_EQ(c.ours_wins, 2u);
  EXPECT_EQ(c.ties, 1u);
  EXPECT_EQ(c.baseline_wins, 1u);
  EXPECT_EQ(c.ours_collisions, 1u);
  EXPECT_EQ(c.baseline_collisions, 0u);
  EXPECT_EQ(c.ours_only_failed, 1u);
  EXPECT_EQ(c.baseline_only_failed, 0u);
  EXPECT_NEAR(c.diff_mean_s, (-1.0 + 0.05 + 0.5 - 0.2) / 4, 1e-12);
  EXPECT_LE(c.diff_ci.lo, c.diff_mean_s);
  EXPECT_GE(c.diff_ci.hi, c.diff_mean_s);
  EXPECT_NEAR(c.not_slower_rate(), 0.75, 1e-12);
}

TEST(Paired, BootstrapIntervalHoldsTheMeanIsDeterministicAndNarrowsWithMoreScenarios) {
  EXPECT_EQ(bootstrap_mean_ci({}).lo, 0.0);
  const Interval same = bootstrap_mean_ci({0.3, 0.3, 0.3});
  EXPECT_DOUBLE_EQ(same.lo, 0.3);
  EXPECT_DOUBLE_EQ(same.hi, 0.3);
  std::mt19937_64 gen(7);
  std::normal_distribution<double> noise(-0.5, 1.0);
  std::vector<double> few, many;
  for (int i = 0; i < 20; ++i) few.push_back(noise(gen));
  for (int i = 0; i < 2000; ++i) many.push_back(noise(gen));
  for (const auto* d : {&few, &many}) {
    double mean = 0.0;
    for (double x : *d) mean += x / static_cast<double>(d->size());
    const Interval ci = bootstrap_mean_ci(*d);
    EXPECT_LT(ci.lo, mean);
    EXPECT_GT(ci.hi, mean);
    EXPECT_EQ(bootstrap_mean_ci(*d).lo, ci.lo);  // the same differences, the same interval
  }
  const Interval a = bootstrap_mean_ci(few), b = bootstrap_mean_ci(many);
  EXPECT_LT(b.hi - b.lo, a.hi - a.lo);
  // About the normal theory's width for 2000 draws of sd 1: 2 x 1.96 / sqrt(2000) = 0.088.
  EXPECT_NEAR(b.hi - b.lo, 0.088, 0.015);
  EXPECT_LT(b.lo, -0.5 + 0.1);
  EXPECT_GT(b.hi, -0.5 - 0.1);
}

TEST(Paired, TwinsAreThePlannersThatDifferOnlyInTheirPaths) {
  const std::string ep = R"({"name": "s#N", "planner": {"paths": "P", "solver": "S", "oracle": O}})";
  auto planner = [&](const std::string& name, const std::string& kind, const std::string& paths, const std::string& solver,
                     bool oracle) {
    std::string e = ep;
    e.replace(e.find("P"), 1, paths);
    e.replace(e.find("\"S\""), 3, "\"" + solver + "\"");
    e.replace(e.find(": O"), 3, oracle ? ": true" : ": false");
    return R"({"name": ")" + name + R"(", "kind": ")" + kind + R"(", "first_episode": )" + e + "}";
  };
  // The stop-line baseline listed first: the road-geometry twin still comes first.
  const std::string sweep = "{\"planners\": [" + planner("stop_line_abt", "pomdp", "stop_line", "abt", false) + "," +
                            planner("ctp_abt", "pomdp", "ctp", "abt", false) + "," +
                            planner("baseline_abt", "pomdp", "baseline", "abt", false) + "," +
                            planner("ctp_pomcp", "pomdp", "ctp", "pomcp", false) + "," +
                            planner("stop_line_pomcp", "pomdp", "stop_line", "pomcp", false) + "," +
                            planner("oracle_abt", "pomdp", "ctp", "abt", true) + "," +
                            planner("gap", "gap_acceptance", "ctp", "abt", false) + "]}";
  const std::vector<Twin> t = twins_from_fingerprint(sweep, "sweep.json");
  // No baseline-path oracle twin; a rule-based planner has none; POMCP only its stop-line one.
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[0].ours, "ctp_abt");
  EXPECT_EQ(t[0].baseline, "baseline_abt");
  EXPECT_EQ(t[1].ours, "ctp_abt");
  EXPECT_EQ(t[1].baseline, "stop_line_abt");
  EXPECT_EQ(t[2].ours, "ctp_pomcp");
  EXPECT_EQ(t[2].baseline, "stop_line_pomcp");
  try {
    twins_from_fingerprint("{\"planners\": [{\"name\": 1}]}", "out/sweep.json");
    FAIL() << "expected an error";
  } catch (const InvalidInputError& e) {
    EXPECT_NE(std::string(e.what()).find("out/sweep.json"), std::string::npos) << e.what();
  }
}

TEST(Paired, WaitingForAStraightGoingVehicleIsAtLeastASecondAboveTheQuickestPass) {
  std::vector<PairedScenario> ss(4);
  ss[0].intention = "left", ss[0].baseline_ttp_s = 5.0;
  ss[1].intention = "straight", ss[1].baseline_ttp_s = 5.9;
  ss[2].intention = "straight", ss[2].baseline_ttp_s = 6.0;
  ss[3].intention = "straight";  // did not pass
  for (std::size_t i = 0; i < ss.size(); ++i) ss[i].scenario = i;
  const std::vector<PairedScenario> w = waiting_for_straight(ss);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].scenario, 2u);
}

TEST(Paired, TheSummarySectionBreaksTheComparisonDownWhereScenariosDiffer) {
  std::vector<EpisodeRow> rows;
  for (std::size_t k = 0; k < 6; ++k) {
    rows.push_back(row(k, "ours", kGoal, 6.0));
    rows.push_back(row(k, "base", kGoal, k % 2 ? 7.0 : 6.0));
  }
  const std::vector<TwinPairing> cmp = pair_twins(rows, {kTwin});
  const std::string md = paired_markdown(cmp);
  EXPECT_NE(md.find("### ours against base"), std::string::npos) << md;
  EXPECT_NE(md.find("| oncoming vehicles |"), std::string::npos) << md;
  EXPECT_NE(md.find("| oncoming speed m/s |"), std::string::npos) << md;
  EXPECT_EQ(md.find("| first gap m |"), std::string::npos) << md;  // one gap: no table
  // Two vehicles (odd scenarios): ours wins all three by 1 s.
  EXPECT_NE(md.find("| 2 | 3 | -1.00 [-1.00, -1.00] | 100.0 | 0.0 | 0.0 | 100.0 | 0 / 0 |"), std::string::npos) << md;
  EXPECT_EQ(paired_markdown({}), "");
  const std::string ours = paired_csv_cells("ours", cmp), none = paired_csv_cells("base", cmp), head = paired_csv_header();
  EXPECT_EQ(ours.rfind("base,6,6,-0.500,", 0), 0u) << ours;
  EXPECT_EQ(ours.substr(ours.size() - 29), ",3,3,0,1.0000,0,0,,,,,,,,,,,,") << ours;  // no stop-line twin
  EXPECT_EQ(std::count(ours.begin(), ours.end(), ','), std::count(head.begin(), head.end(), ','));
  EXPECT_EQ(std::count(none.begin(), none.end(), ','), std::count(head.begin(), head.end(), ','));
}

// A planner with both baseline twins (data/sweeps/paper_baselines.yaml) carries both comparisons
// in summary.csv, each under its family's columns, whatever the order of the twins.
TEST(Paired, SummaryCsvCarriesEveryTwinOfAPlanner) {
  std::vector<EpisodeRow> rows;
  for (std::size_t k = 0; k < 4; ++k) {
    rows.push_back(row(k, "ours", kGoal, 6.0));
    rows.push_back(row(k, "base", kGoal, 7.0));
    rows.push_back(row(k, "stop", kGoal, 8.0));
  }
  const std::string head = paired_csv_header();
  const auto commas_before = [](const std::string& line, std::size_t at) {
    return std::count(line.begin(), line.begin() + static_cast<std::ptrdiff_t>(at), ',');
  };
  const Twin stop{"ours", "stop", "stop_line"};
  for (const std::vector<Twin>& twins : {std::vector<Twin>{kTwin, stop}, std::vector<Twin>{stop, kTwin}}) {
    const std::string ours = paired_csv_cells("ours", pair_twins(rows, twins));
    EXPECT_EQ(ours.rfind("base,4,4,-1.000,", 0), 0u) << ours;
    const std::size_t at = ours.find(",stop,4,4,-2.000,");
    ASSERT_NE(at, std::string::npos) << ours;
    EXPECT_EQ(commas_before(ours, at + 1), commas_before(head, head.find(",stop_line_paired_baseline,") + 1)) << ours;
    EXPECT_EQ(std::count(ours.begin(), ours.end(), ','), std::count(head.begin(), head.end(), ','));
  }
}

}  // namespace
}  // namespace ctp::eval
