#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <functional>
#include <fstream>
#include <set>
#include <sstream>
#include <tuple>
#include <unistd.h>

#include "ctp/common/error.h"
#include "ctp/eval/runner.h"

namespace ctp::eval {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("ctp_eval_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

TEST(Stats, Wilson) {
  const Interval none = wilson(0, 100);
  EXPECT_DOUBLE_EQ(none.lo, 0.0);
  EXPECT_NEAR(none.hi, 0.037, 0.001);
  const Interval half = wilson(50, 100);
  EXPECT_NEAR(half.lo, 0.404, 0.001);
  EXPECT_NEAR(half.hi, 0.596, 0.001);
}

EpisodeRow row(std::size_t ep, std::size_t sc, const std::string& planner, bool oracle, const std::string& outcome,
               std::optional<double> ttp) {
  EpisodeRow r;
  r.episode = ep;
  r.scenario = sc;
  r.planner = planner;
  r.kind = "pomdp";
  r.oracle = oracle;
  r.seed = sc + 100;
  r.metrics.outcome = parse_named<sim::Outcome>(outcome, "outcome");
  r.metrics.time_to_pass_s = ttp;
  r.intention = "straight";
  r.metrics.path_name = "ctp1";
  return r;
}

TEST(Summary, RatesAndRegretAgainstTheOracleOnPairedScenarios) {
  std::vector<EpisodeRow> rows = {row(0, 0, "a", false, "goal", 6.0),      row(1, 0, "o", true, "goal", 5.0),
                                  row(2, 1, "a", false, "collision", 4.0), row(3, 1, "o", true, "goal", 4.0),
                                  row(4, 2, "a", false, "goal", 9.0),      row(5, 2, "o", true, "timeout", std::nullopt)};
  const auto s = summarize(rows);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].planner, "a");
  EXPECT_EQ(s[0].collision.count, 1u);
  EXPECT_EQ(s[0].goal.count, 2u);
  EXPECT_NEAR(s[0].ttp_mean_s, 7.5, 1e-12);
  ASSERT_TRUE(s[0].regret_mean_s.has_value());
  EXPECT_EQ(s[0].paired, 1u);  // scenario 0 only: the collision and the oracle's timeout do not pair
  EXPECT_NEAR(*s[0].regret_mean_s, 1.0, 1e-12);
  EXPECT_NEAR(*s[0].regret_ratio, 0.2, 1e-12);
  EXPECT_TRUE(s[1].oracle);
  EXPECT_EQ(s[1].timeout.count, 1u);
  const std::string md = summary_markdown(s, "t", 6);
  EXPECT_NE(md.find("a: 1 collision(s)"), std::string::npos);
  EXPECT_NE(md.find("| o |"), std::string::npos);
}

// The breakdown pairs each planner with the oracle within a group: one vehicle, planner a is 20 %
// slower; two vehicles, 50 % slower and one collision; behaviours form a second table.
TEST(Summary, BreakdownByOncomingCountAndBehaviour) {
  std::vector<EpisodeRow> rows = {row(0, 0, "a", false, "goal", 6.0),      row(1, 0, "o", true, "goal", 5.0),
                                  row(2, 1, "a", false, "goal", 6.0),      row(3, 1, "o", true, "goal", 4.0),
                                  row(4, 2, "a", false, "collision", 3.0), row(5, 2, "o", true, "goal", 4.0)};
  for (EpisodeRow& r : rows) {
    r.oncoming = r.scenario == 0 ? 1 : 2;
    r.behaviour = r.scenario == 2 ? "noisy" : "constant_speed";
  }
  const std::string md = breakdown_markdown(rows, summarize(rows));
  EXPECT_NE(md.find("### By number of oncoming vehicles"), std::string::npos);
  EXPECT_NE(md.find("| planner | 1 | 2 |"), std::string::npos);
  EXPECT_NE(md.find("| a | 6.00 (+20.0%) | 6.00 (+50.0%) / 1 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| o | 5.00 | 4.00 |"), std::string::npos) << md;
  EXPECT_NE(md.find("### By behaviour"), std::string::npos);
  EXPECT_NE(md.find("| planner | constant_speed | noisy |"), std::string::npos);
  EXPECT_NE(md.find("| a | 6.00 (+33.3%) | – / 1 |"), std::string::npos) << md;
  // One group only: nothing to break down.
  for (EpisodeRow& r : rows) {
    r.oncoming = 1;
    r.behaviour = "noisy";
  }
  EXPECT_EQ(breakdown_markdown(rows, summarize(rows)), "");
}

TEST(Results, CsvRoundTripAndInterruptedLastLine) {
  EpisodeRow r = row(12, 4, "ctp", false, "goal", 6.25);
  r.metrics.min_ttc_s = 1.5;
  r.metrics.decisions = 30;
  const EpisodeRow back = parse_episode_row(to_csv(r), "f.csv", 2);
  EXPECT_EQ(to_csv(back), to_csv(r));
  EpisodeRow none = row(13, 4, "x", true, "timeout", std::nullopt);
  EXPECT_FALSE(parse_episode_row(to_csv(none), "f.csv", 3).metrics.time_to_pass_s.has_value());
  EXPECT_THROW(parse_episode_row("1,2,3", "f.csv", 4), InvalidInputError);
  try {
    std::string bad = to_csv(r);
    bad.replace(bad.find("goal"), 4, "lost");
    parse_episode_row(bad, "f.csv", 5);
    FAIL();
  } catch (const InvalidInputError& e) {
    EXPECT_NE(std::string(e.what()).find("f.csv:5: outcome"), std::string::npos);
  }
  // A row edited by hand or by another tool: non-finite, negative or out-of-range values are
  // refused, not carried into the summary (nan, a negative distance, 99999999999 vehicles).
  {
    const std::string good = to_csv(r);
    auto with_field = [&](std::size_t k, const std::string& v) {
      std::vector<std::string> f;
      std::string cur;
      for (char c : good + ",") {
        if (c == ',') {
          f.push_back(cur);
          cur.clear();
        } else {
          cur += c;
        }
      }
      f[k] = v;
      std::string out;
      for (std::size_t i = 0; i < f.size(); ++i) out += (i ? "," : "") + f[i];
      return out;
    };
    // The column of `name` in the header.
    auto column = [](const std::string& name) {
      const std::string h = "," + episodes_csv_header() + ",";
      const auto at = h.find("," + name + ",");
      EXPECT_NE(at, std::string::npos) << name;
      return static_cast<std::size_t>(std::count(h.begin(), h.begin() + static_cast<std::ptrdiff_t>(at) + 1, ',')) - 1;
    };
    for (const auto& [what, v] : std::vector<std::pair<std::string, std::string>>{
             {"time_to_pass_s", "nan"}, {"min_distance_m", "-3"}, {"duration_s", "inf"},
             {"oncoming", "99999999999"}, {"oracle", "7"}, {"fallbacks", "31"}, {"overrides_unsafe", "-1"}}) {
      try {
        parse_episode_row(with_field(column(what), v), "f.csv", 6);
        ADD_FAILURE() << what << " = " << v << " accepted";
      } catch (const InvalidInputError& e) {
        EXPECT_NE(std::string(e.what()).find("f.csv:6: " + what), std::string::npos) << e.what();
      }
    }
  }
  const fs::path d = fresh_dir("csv");
  fs::create_directories(d);
  {
    std::ofstream f(d / "episodes.csv");
    f << episodes_csv_header() << '\n' << to_csv(r) << '\n' << to_csv(none).substr(0, 10);
  }
  bool partial = false;
  const auto rows = read_episodes((d / "episodes.csv").string(), &partial);
  EXPECT_TRUE(partial);
  EXPECT_EQ(rows.size(), 1u);
  fs::remove_all(d);
}

// The avoidability verdict and its evidence come back as written; its cells are empty exactly
// when the row has none.
TEST(Results, TheAvoidabilityVerdictRoundTrips) {
  EpisodeRow r = row(3, 1, "ctp", false, "collision", std::nullopt);
  r.metrics.avoidability = sim::Avoidability{true, 2, 1.5, 3.25, 0.8125, "ctp2:-8.0/1.50/+0.0", 17};
  const EpisodeRow back = parse_episode_row(to_csv(r), "f.csv", 2);
  ASSERT_TRUE(back.metrics.avoidability.has_value());
  EXPECT_TRUE(back.metrics.avoidability->avoidable);
  EXPECT_EQ(back.metrics.avoidability->vehicle_id, 2);
  EXPECT_EQ(back.metrics.avoidability->motion, "ctp2:-8.0/1.50/+0.0");
  EXPECT_EQ(to_csv(back), to_csv(r));
  EpisodeRow clean = row(4, 1, "ctp", false, "goal", 6.0);
  EXPECT_FALSE(parse_episode_row(to_csv(clean), "f.csv", 3).metrics.avoidability.has_value());
  // A verdict's evidence without the verdict (or the reverse) is refused.
  std::string half = to_csv(r);
  half.replace(half.find(",1,2,1.500,"), 11, ",,2,1.500,");
  EXPECT_THROW(parse_episode_row(half, "f.csv", 4), InvalidInputError);
  // The summaries count them apart.
  EpisodeRow unavoidable = r;
  unavoidable.episode = 5;
  unavoidable.metrics.avoidability->avoidable = false;
  const auto sums = summarize({r, unavoidable, clean});
  ASSERT_EQ(sums.size(), 1u);
  EXPECT_EQ(sums[0].collisions_avoidable, 1u);
  EXPECT_EQ(sums[0].collisions_unavoidable, 1u);
  EXPECT_NE(summary_markdown(sums, "t", 3).find("| ctp | 1 | 1 | 0 | 0 |"), std::string::npos);
}

Scenario one_vehicle(intersection::Intention intention, double distance_m, double speed_mps) {
  Scenario s;
  s.oncoming.push_back({});
  s.oncoming[0].intention = intention;
  s.oncoming[0].distance_m = distance_m;
  s.oncoming[0].speed_mps = speed_mps;
  s.budget = {50, 0.0};
  return s;
}

TEST(Agents, RuleAgentsPassWithoutCollisionAndCautiousIsSlower) {
  for (intersection::Intention it : intersection::kIntentions) {
    Scenario s = one_vehicle(it, 20.0, 8.0);
    s.seed = 5;
    PlannerSpec gap{"gap", AgentKind::gap_acceptance};
    PlannerSpec cautious{"cautious", AgentKind::cautious};
    const auto g = run_scenario(s, *make_agent(gap, s));
    const auto c = run_scenario(s, *make_agent(cautious, s));
    EXPECT_EQ(g.metrics.outcome, sim::Outcome::goal) << intersection::to_string(it);
    EXPECT_EQ(c.metrics.outcome, sim::Outcome::goal) << intersection::to_string(it);
    ASSERT_TRUE(g.metrics.time_to_pass_s && c.metrics.time_to_pass_s);
    EXPECT_GE(*c.metrics.time_to_pass_s, *g.metrics.time_to_pass_s - 1e-9) << intersection::to_string(it);
    EXPECT_EQ(g.metrics.path_name, "ctp1");
  }
  // No traffic: straight through without stopping.
  Scenario empty;
  PlannerSpec gap{"gap", AgentKind::gap_acceptance};
  const auto r = run_scenario(empty, *make_agent(gap, empty));
  EXPECT_EQ(r.metrics.outcome, sim::Outcome::goal);
  for (const auto& st : r.steps) EXPECT_GT(st.ego_v_mps, 0.5);
}

TEST(Progress, BarAndEstimate) {
  EXPECT_EQ(progress_line(5, 10, 5.0, 10), "[#####.....] 5/10 episodes  1.0/s  ETA 0:00:05");
  EXPECT_NE(progress_line(0, 10, 0.0, 10).find("--:--"), std::string::npos);
}

}  // namespace
}  // namespace ctp::eval

namespace ctp::eval {
namespace {

// ego.stop_required holds every planner alike: each one comes to a full stop with its front at the
// stop line before it passes it, then turns to its goal (one oncoming vehicle far away, 50
// iterations per decision for the POMDP planners).
TEST(Agents, EveryPlannerStopsAtTheLineWhenAStopIsRequired) {
  Scenario s = one_vehicle(intersection::Intention::straight, 60.0, 8.0);
  s.ego.stop_required = true;
  const double stop_at = -0.5 * s.ego.size.length_m;
  std::vector<PlannerSpec> planners = {{"ours", AgentKind::pomdp}, {"gap", AgentKind::gap_acceptance}, {"cautious", AgentKind::cautious}};
  planners.push_back({"baseline", AgentKind::pomdp, scene::PathFamily::baseline});
  PlannerSpec oracle{"oracle", AgentKind::pomdp};
  oracle.oracle = true;
  planners.push_back(oracle);
  for (const PlannerSpec& p : planners) {
    const sim::EpisodeResult r = run_scenario(s, *make_agent(p, s));
    EXPECT_EQ(r.metrics.outcome, sim::Outcome::goal) << p.name;
    bool stopped = false;
    for (const sim::StepRecord& st : r.steps) {
      if (!stopped && st.ego_v_mps < s.world.stop_speed_mps && std::abs(st.ego_s_m - stop_at) <= s.world.stop_zone_m) stopped = true;
      if (!stopped) {
        EXPECT_LE(st.ego_s_m, stop_at + 0.4) << p.name << " t " << st.t_s;
      }
    }
    EXPECT_TRUE(stopped) << p.name;
  }
}

}  // namespace
}  // namespace ctp::eval
