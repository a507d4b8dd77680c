#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <functional>
#include <optional>
#include <fstream>
#include <set>
#include <sstream>
#include <tuple>
#include <unistd.h>

#include "ctp/common/error.h"
#include "ctp/common/testing/error_message.h"
#include "ctp/common/testing/interaction_data.h"
#include "ctp/eval/runner.h"
#include "ctp/maps/map_turns.h"
#include "ctp/maps/test_fixtures.h"
#include "ctp/io/scenario_file.h"
#include "ctp/io/sweep_file.h"

namespace ctp::io {
namespace {

namespace fs = std::filesystem;
using namespace ctp::eval;  // NOLINT: the sweep types under test

std::string without_timing(const EpisodeRow& r) {
  EpisodeRow c = r;
  c.metrics.planning_mean_ms = 0;
  c.metrics.planning_p99_ms = 0;
  return to_csv(c);
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("ctp_sweep_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

SweepSpec sweep_from(const std::string& text) {
  return parse_sweep(io::YamlValue::load_string(text, "test.yaml"), CTP_SOURCE_DIR);
}

/// The error sweep_from(text) throws, or "(no error)".
std::string message(const std::string& text) {
  return ctp::testing::error_message([&] { return sweep_from(text); });
}

const char* kGrid = R"(
name: tiny
seed: 7
mode: grid
repeats: 2
planners:
  - {name: ctp, kind: pomdp, paths: ctp, solver: abt}
  - {name: oracle, kind: pomdp, paths: ctp, solver: abt, oracle: true}
  - {name: gap, kind: gap_acceptance, gap_s: 4.5}
scenarios:
  intersections: [data/intersections/default.yaml]
  oncoming: [1, 2]
  intentions: [left, straight, right]
  speeds_mps: [6, 10]
  gaps_m: [25]
  behaviours: [constant_speed, change_of_mind]
planner:
  budget: {iterations: 40}
run: {time_limit_s: 30}
)";

TEST(Sweep, GridEnumeratesEveryCombinationWithPairedSeeds) {
  const SweepSpec s = sweep_from(kGrid);
  ASSERT_EQ(s.num_scenarios(), 2u * 3u * 2u * 2u * 2u);  // counts x intentions x speeds x behaviours x repeats
  EXPECT_EQ(s.num_episodes(), s.num_scenarios() * 3u);
  EXPECT_EQ(s.oracle_index(), 1);
  std::set<std::tuple<std::size_t, int, double, int>> combos;
  std::set<std::uint64_t> seeds;
  for (std::size_t k = 0; k < s.num_scenarios(); ++k) {
    const EpisodeSpec a = make_episode(s, k * 3);
    const EpisodeSpec b = make_episode(s, k * 3 + 2);
    EXPECT_EQ(a.seed, b.seed);
    EXPECT_EQ(a.scenario_def.oncoming.size(), b.scenario_def.oncoming.size());
    EXPECT_EQ(a.scenario_def.oncoming[0].intention, b.scenario_def.oncoming[0].intention);
    EXPECT_TRUE(a.scenario_def.planner.oracle == false);
    EXPECT_TRUE(make_episode(s, k * 3 + 1).scenario_def.planner.oracle);
    const auto& o = a.scenario_def.oncoming;
    combos.insert({o.size(), static_cast<int>(o[0].intention), o[0].speed_mps, static_cast<int>(a.behaviour)});
    seeds.insert(a.seed);
    if (a.behaviour == Variant::change_of_mind) {
      ASSERT_TRUE(o[0].change_at_s.has_value());
      EXPECT_NE(o[0].change_to, o[0].intention);
    }
    if (o.size() == 2) {
      EXPECT_DOUBLE_EQ(o[1].distance_m - o[0].distance_m, 20.0);
    }
  }
  EXPECT_EQ(combos.size(), s.num_scenarios() / 2);  // each grid point twice (repeats)
  EXPECT_EQ(seeds.size(), s.num_scenarios());
  // The same index resolves to the same episode every time.
  EXPECT_EQ(io::to_json(make_episode(s, 17).scenario_def), io::to_json(make_episode(s, 17).scenario_def));
  // The other vehicles follow one another unless the sweep's run block says not.
  EXPECT_TRUE(make_episode(s, 0).scenario_def.world.car_following);
  std::string off = kGrid;
  off.replace(off.find("run: {time_limit_s: 30}"), 23, "run: {time_limit_s: 30, car_following: false}");
  EXPECT_FALSE(make_episode(sweep_from(off), 0).scenario_def.world.car_following);
  EXPECT_THROW(make_episode(s, s.num_episodes()), InvalidInputError);
}

TEST(Sweep, RandomDrawsStayInTheSpaceAndDependOnTheSeed) {
  std::string text = R"(
name: r
seed: 3
mode: random
draws: 50
planners: [{name: gap, kind: gap_acceptance}]
scenarios: {oncoming: [1, 4], speeds_mps: [5, 12], behaviours: [noisy, late_appearance], styles: [aggressive, conservative]}
planner: {budget: {iterations: 10}}
)";
  const SweepSpec s = sweep_from(text);
  ASSERT_EQ(s.num_episodes(), 50u);
  std::set<std::size_t> counts;
  for (std::size_t i = 0; i < 50; ++i) {
    const EpisodeSpec e = make_episode(s, i);
    const auto& o = e.scenario_def.oncoming;
    counts.insert(o.size());
    EXPECT_TRUE(o.size() == 1 || o.size() == 4);
    EXPECT_TRUE(o[0].speed_mps == 5.0 || o[0].speed_mps == 12.0);
    if (e.behaviour == Variant::late_appearance) {
      EXPECT_DOUBLE_EQ(o.back().appear_s, 2.0);
    }
    if (e.behaviour == Variant::noisy) {
      EXPECT_EQ(o[0].behaviour, sim::Behaviour::noisy);
    }
    EXPECT_NE(o[0].style, sim::DrivingStyle::neutral);
  }
  EXPECT_EQ(counts.size(), 2u);
  text.replace(text.find("seed: 3"), 7, "seed: 4");
  const SweepSpec t = sweep_from(text);
  EXPECT_NE(make_episode(s, 0).seed, make_episode(t, 0).seed);
}

// The newer variants and per-vehicle choices: each applies as documented, lanes beyond an arm's
// stay within it, and a sweep that does not use them draws its episodes as before.
TEST(Sweep, CreepingStoppedSpeedChangeMixedAndLateCloseIn) {
  const std::string text = R"(
name: v
seed: 5
mode: random
draws: 300
planners: [{name: gap, kind: gap_acceptance}]
scenarios:
  intersections: [data/intersections/default.yaml, data/intersections/asymmetric.yaml]
  oncoming: [1, 3]
  behaviours: [creeping, stopped, speed_change, late_appearance, mixed]
  lanes: [0, 1]
  creep_speeds_mps: [1.5]
  move_off_s: [2.5]
  speed_change_at_s: [1.0]
  speed_change_to_mps: [15]
  late_times_s: [3]
  late_distances_m: [6]
planner: {budget: {iterations: 10}}
)";
  const SweepSpec s = sweep_from(text);
  std::set<Variant> seen;
  std::set<int> lanes_default;
  for (std::size_t i = 0; i < s.num_episodes(); ++i) {
    const EpisodeSpec e = make_episode(s, i);
    const auto& o = e.scenario_def.oncoming;
    seen.insert(e.behaviour);
    for (const auto& v : o) {
      if (e.intersection == "asymmetric") {
        EXPECT_EQ(v.lane, 0);  // its north arm has one inbound lane
      } else {
        lanes_default.insert(v.lane);
      }
      EXPECT_NO_THROW(v.validate());
    }
    switch (e.behaviour) {
      case Variant::creeping: EXPECT_EQ(o[0].start_speed_mps, std::optional<double>(1.5)); EXPECT_EQ(o[0].move_off_s, std::optional<double>(2.5)); break;
      case Variant::stopped: EXPECT_EQ(o[0].start_speed_mps, std::optional<double>(0.0)); break;
      case Variant::speed_change: EXPECT_EQ(o[0].speed_change_to_mps, std::optional<double>(15.0)); break;
      case Variant::late_appearance:
        EXPECT_DOUBLE_EQ(o.back().appear_s, 3.0);
        EXPECT_DOUBLE_EQ(o.back().distance_m, 6.0);
        break;
      default: break;
    }
    if (e.behaviour != Variant::mixed) {
      for (std::size_t j = 1; j < o.size(); ++j) EXPECT_FALSE(o[j].start_speed_mps.has_value() || o[j].speed_change_at_s.has_value());
    }
  }
  EXPECT_EQ(seen.size(), 5u);
  EXPECT_EQ(lanes_default, (std::set<int>{0, 1}));
  // The per-vehicle lists, set or not, change nothing in the episodes of the older variants.
  const char* old_space = "  behaviours: [constant_speed, noisy, change_of_mind, late_appearance, slow_to_turn]\n";
  std::string a = text;
  a.replace(a.find("  behaviours:"), a.find("  lanes:") - a.find("  behaviours:"), old_space);
  a.replace(a.find("  lanes: [0, 1]\n"), 16, "");
  a.replace(a.find("  late_times_s: [3]\n"), 20, "");
  a.replace(a.find("  late_distances_m: [6]\n"), 24, "");
  std::string b = a;
  b.replace(b.find("  creep_speeds_mps: [1.5]\n"), 26, "");
  b.replace(b.find("  speed_change_to_mps: [15]\n"), 28, "");
  const SweepSpec sa = sweep_from(a), sb = sweep_from(b);
  for (std::size_t i = 0; i < 40; ++i) EXPECT_EQ(io::to_json(make_episode(sa, i).scenario_def), io::to_json(make_episode(sb, i).scenario_def)) << i;
}

// A sweep over a map's movements (a synthetic map written by the test), with the oncoming vehicles
// on the arm opposite each ego approach; its episodes run and are safe.
TEST(Sweep, MapMovementsWithTheOppositeApproach) {
  const fs::path dir = fresh_dir("maps");
  fs::create_directories(dir);
  maps::testing::FourWaySpec spec;
  spec.box_half_m = 12.0;
  spec.rotation_rad = 0.4;
  maps::testing::write_file(dir / "fourway.osm", maps::testing::four_way_osm(spec));
  const std::string movements = [&] {
    const auto map = maps::parse_lanelet_map(maps::testing::four_way_osm(spec), "fourway.osm");
    const auto turns = maps::left_turns_of_map(map, maps::find_junctions(map), {});
    std::string out;
    for (std::size_t i = 0; i < 2 && i < turns.size(); ++i) {
      out += (out.empty() ? "" : ", ") + std::string("{map: fourway.osm, movement: \"") + turns[i].movement.name + "\"}";
    }
    return out;
  }();
  const std::string text = "name: m\nmode: grid\nplanners: [{name: ctp, kind: pomdp}]\nscenarios:\n  intersections: [" +
                           movements + "]\n  intentions: [straight]\n  speeds_mps: [8]\n  gaps_m: [25]\n" +
                           "planner: {budget: {iterations: 100}}\n";
  const SweepSpec s = parse_sweep(io::YamlValue::load_string(text, "maps.yaml"), dir.string());
  ASSERT_EQ(s.num_episodes(), 2u);
  std::set<intersection::Arm> ego_arms;
  for (std::size_t i = 0; i < s.num_episodes(); ++i) {
    const EpisodeSpec e = make_episode(s, i);
    ASSERT_NE(e.scenario_def.intersection.site, nullptr);
    const intersection::Arm ego = e.scenario_def.intersection.ego_approach;
    ego_arms.insert(ego);
    EXPECT_EQ(e.scenario_def.oncoming.at(0).approach, intersection::Intersection::exit_arm(ego, intersection::Intention::straight));
    const sim::EpisodeResult r = eval::run_scenario(e.scenario_def);
    EXPECT_EQ(r.metrics.outcome, sim::Outcome::goal) << e.intersection;
    EXPECT_FALSE(r.metrics.too_close) << e.intersection;
  }
  EXPECT_EQ(ego_arms.size(), 2u);  // two movements from two approaches: two opposite arms
  // A fixed arm that is the ego's own approach of one movement is an error naming the intersection.
  std::string bad = text;
  bad.replace(bad.find("  intentions"), 0, "  approach: " + std::string(intersection::to_string(*ego_arms.begin())) + "\n");
  EXPECT_THROW(parse_sweep(io::YamlValue::load_string(bad, "maps.yaml"), dir.string()), InvalidInputError);
  fs::remove_all(dir);
}

// The episode count is a product of list lengths: checked without wrapping (a product past 2^64
// once wrapped to "no episodes") and bounded, whatever the lists.
TEST(Sweep, EpisodeCountsAboveTheLimitAreRefusedWithTheirCount) {
  const std::string head = "planners: [{name: a, kind: cautious}, {name: b, kind: cautious}]\nplanner: {budget: {iterations: 10}}\n";
  auto list = [](int n, int value) {
    std::string out = "[";
    for (int i = 0; i < n; ++i) {
      if (i > 0) out += ',';
      out += std::to_string(value);  // appended alone: GCC 12 warns falsely (-Wrestrict) on "," + std::to_string
    }
    out += ']';
    return out;
  };
  // 3 intentions * 10^15 * 2 planners, and 3 * 10^18 * 64 (past 2^64), and exactly the limit + 2.
  const std::string huge = head + "repeats: 1000\nscenarios: {speeds_mps: " + list(1000, 5) + ", gaps_m: " + list(1000, 30) +
                           ", ego_speeds_mps: " + list(1000, 5) + ", ego_distances_m: " + list(1000, 20) + "}\n";
  EXPECT_EQ(message(huge), "test.yaml:1:1: (document): 3000000000000000 scenarios times 2 planners: expected at most 10000000 "
                           "episodes (fewer list entries, repeats or draws)");
  const std::string past64 = huge.substr(0, huge.size() - 2) + ", headways_m: " + list(1000, 20) + ", oncoming: " + list(64, 1) + "}\n";
  EXPECT_NE(message(past64).find("more than 2^64 scenarios times 2 planners"), std::string::npos) << message(past64).substr(0, 300);
  const std::string over = head + "mode: random\ndraws: 5000001\nscenarios: {}\n";
  EXPECT_NE(message(over).find("5000001 scenarios times 2 planners: expected at most 10000000 episodes"), std::string::npos) << message(over);
  const std::string at = head + "mode: random\ndraws: 5000000\nscenarios: {}\n";
  EXPECT_EQ(sweep_from(at).num_episodes(), eval::kMaxEpisodes);
}

TEST(Sweep, ErrorsNameTheFileLineAndField) {
  const std::string planners = "planners: [{name: a, kind: pomdp}]\nplanner: {budget: {iterations: 10}}\n";
  EXPECT_NE(message("name: x\nsceanrios: {}\n" + planners).find("test.yaml:2"), std::string::npos);
  EXPECT_NE(message("mode: random\n" + planners + "scenarios: {}\n").find("draws"), std::string::npos);
  EXPECT_NE(message("planners: [{name: a, kind: pomdp, gap_s: 3}]\nplanner: {budget: {iterations: 10}}\nscenarios: {}\n")
                .find("gap_s"),
            std::string::npos);
  EXPECT_NE(message("planners: [{name: a, kind: greedy}]\nscenarios: {}\n").find("kind"), std::string::npos);
  EXPECT_NE(message(planners + "scenarios: {oncoming: [9]}\n").find("1 to 8"), std::string::npos);
  EXPECT_NE(message(planners + "scenarios: {speeds_mps: [40]}\n").find("speeds_mps"), std::string::npos);
  EXPECT_NE(message("planners: [{name: a}, {name: a}]\nplanner: {budget: {iterations: 10}}\nscenarios: {}\n").find("duplicate"),
            std::string::npos);
  EXPECT_NE(message("planners: [{name: a}]\nscenarios: {}\n").find("budget"), std::string::npos);
  EXPECT_NE(message(planners + "scenarios: {intersections: [{name: \"a,b\"}]}\n").find("expected no comma, quote or line break"),
            std::string::npos);
  EXPECT_NE(message("planners: [{name: a, kind: pomdp, oracle: true}, {name: b, kind: pomdp, oracle: true}]\n"
                    "planner: {budget: {iterations: 10}}\nscenarios: {}\n")
                .find("a second oracle planner"),
            std::string::npos);
  // An oracle of limited foresight: per POMDP planner, a distance, and not an oracle too.
  const std::string budget = "planner: {budget: {iterations: 10}}\nscenarios: {}\n";
  for (const auto& [text, what] : std::vector<std::pair<std::string, std::string>>{
           {"planners: [{name: a, kind: pomdp, told_within_m: -3}]\n" + budget, "told_within_m = -3: expected 0 to 1000 m"},
           {"planners: [{name: a, kind: pomdp, oracle: true, told_within_m: 5}]\n" + budget, "not with oracle: true"},
           {"planners: [{name: a, kind: cautious, told_within_m: 5}]\n" + budget, "only for kind: pomdp"},
           {"planners: [{name: a, kind: pomdp}]\nplanner: {budget: {iterations: 10}, told_within_m: 5}\nscenarios: {}\n",
            "chosen per planner"}}) {
    EXPECT_NE(message(text).find(what), std::string::npos) << text << " -> " << message(text);
  }
  {
    const SweepSpec sw = sweep_from("planners: [{name: a, kind: pomdp, told_within_m: 12.5}, {name: o, kind: pomdp, oracle: true}]\n"
                                    "planner: {budget: {iterations: 10}}\nscenarios: {}\n");
    EXPECT_EQ(sw.oracle_index(), 1);  // the reference stays the oracle
    const EpisodeSpec e = make_episode(sw, 0);
    ASSERT_TRUE(e.scenario_def.planner.told_within_m.has_value());
    EXPECT_EQ(*e.scenario_def.planner.told_within_m, 12.5);
    EXPECT_FALSE(e.scenario_def.planner.oracle);
    EXPECT_FALSE(make_episode(sw, 1).scenario_def.planner.told_within_m.has_value());
  }
  // Ratios in the shared planner section would be dropped when each scenario sets its intersection.
  EXPECT_NE(message("planners: [{name: a, kind: pomdp}]\nplanner: {budget: {iterations: 10}, ratios: [0.3]}\nscenarios: {}\n")
                .find("planner.ratios: the critical ratios come with each intersection"),
            std::string::npos);
}

const char* kTiny = R"(
name: tiny
seed: 11
mode: grid
planners:
  - {name: ctp, kind: pomdp, paths: ctp, solver: abt}
  - {name: gap, kind: gap_acceptance}
scenarios:
  oncoming: [1]
  intentions: [straight, right]
  speeds_mps: [8]
  gaps_m: [25]
planner:
  budget: {iterations: 30}
run: {time_limit_s: 25}
)";

std::vector<std::string> sorted_rows(const fs::path& dir) {
  std::vector<EpisodeRow> rows = read_episodes((dir / "episodes.csv").string());
  std::sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a.episode < b.episode; });
  std::vector<std::string> out;
  for (const auto& r : rows) out.push_back(without_timing(r));
  return out;
}

TEST(Runner, ResultsDoNotDependOnJobsAndAResumedRunCompletesTheSame) {
  const SweepSpec s = sweep_from(kTiny);
  ASSERT_EQ(s.num_episodes(), 4u);
  const fs::path one = fresh_dir("one"), two = fresh_dir("two"), resumed = fresh_dir("resumed");
  RunOptions o;
  o.out_dir = one.string();
  const RunStats a = run_sweep(s, o);
  EXPECT_EQ(a.ran, 4u);
  o.out_dir = two.string();
  o.jobs = 2;
  run_sweep(s, o);
  EXPECT_EQ(sorted_rows(one), sorted_rows(two));
  // Resume: one episode, then the rest; a third run has nothing to do.
  o.out_dir = resumed.string();
  o.max_new = 1;
  EXPECT_EQ(run_sweep(s, o).ran, 1u);
  o.max_new = 0;
  const RunStats b = run_sweep(s, o);
  EXPECT_EQ(b.skipped, 1u);
  EXPECT_EQ(b.ran, 3u);
  EXPECT_EQ(run_sweep(s, o).ran, 0u);
  EXPECT_EQ(sorted_rows(one), sorted_rows(resumed));
  // Any single episode rerun alone gives its row.
  EXPECT_EQ(without_timing(run_sweep_episode(s, 2)), sorted_rows(one)[2]);
  EXPECT_TRUE(fs::exists(one / "summary.csv"));
  EXPECT_TRUE(fs::exists(one / "summary.md"));
  // Another sweep's directory is refused.
  SweepSpec other = s;
  other.seed = 12;
  o.out_dir = one.string();
  EXPECT_THROW(run_sweep(other, o), InvalidInputError);
  // So is the same sweep with another budget (its rows would not be comparable).
  SweepSpec budget = s;
  budget.base.budget.iterations = 31;
  EXPECT_THROW(run_sweep(budget, o), InvalidInputError);
  EXPECT_TRUE(fs::exists(one / "sweep.json"));
  for (const auto& d : {one, two, resumed}) fs::remove_all(d);
}

TEST(Runner, ShardsMergeIntoTheWholeSweep) {
  const SweepSpec s = sweep_from(kTiny);
  const fs::path whole = fresh_dir("whole"), s0 = fresh_dir("s0"), s1 = fresh_dir("s1"), merged = fresh_dir("merged");
  RunOptions o;
  o.out_dir = whole.string();
  run_sweep(s, o);
  o.shards = 2;
  o.shard = 0;
  o.out_dir = s0.string();
  EXPECT_EQ(run_sweep(s, o).total, 2u);
  o.shard = 1;
  o.out_dir = s1.string();
  run_sweep(s, o);
  const MergeStats ms = merge_shards(s, "tiny.yaml", {s0.string(), s1.string()}, merged.string());
  EXPECT_EQ(ms.episodes, 4u);
  EXPECT_EQ(ms.expected, 4u);
  EXPECT_TRUE(ms.cut_shards.empty());
  EXPECT_EQ(sorted_rows(whole), sorted_rows(merged));
  // A shard stopped while writing its last row: that episode is left out, and the merge says so.
  const fs::path cut = fresh_dir("s1cut"), partial = fresh_dir("partial");
  fs::create_directories(cut);
  fs::copy_file(s1 / "sweep.json", cut / "sweep.json");
  {
    std::ifstream in(s1 / "episodes.csv");
    std::stringstream ss;
    ss << in.rdbuf();
    std::string text = ss.str();
    text.resize(text.size() - 10);  // into the last row
    std::ofstream(cut / "episodes.csv") << text;
  }
  const MergeStats mc = merge_shards(s, "tiny.yaml", {s0.string(), cut.string()}, partial.string());
  EXPECT_EQ(mc.episodes, 3u);
  EXPECT_EQ(mc.expected, 4u);
  ASSERT_EQ(mc.cut_shards.size(), 1u);
  EXPECT_EQ(mc.cut_shards[0], cut.string());
  fs::remove_all(cut);
  fs::remove_all(partial);
  o.shard = 2;
  EXPECT_THROW(run_sweep(s, o), InvalidInputError);
  for (const auto& d : {whole, s0, s1, merged}) fs::remove_all(d);
}

// Sweep `b` draws the scenarios of sweep `a`: the same seeds, behaviours, vehicles and ego; `check`
// sees each pair of episodes too.
void expect_same_scenarios(const SweepSpec& a, const SweepSpec& b,
                           const std::function<void(const EpisodeSpec&, const EpisodeSpec&)>& check = {}) {
  ASSERT_EQ(b.num_scenarios(), a.num_scenarios());
  for (std::size_t k = 0; k < a.num_scenarios(); ++k) {
    const EpisodeSpec ea = make_episode(a, k * a.planners.size());
    const EpisodeSpec eb = make_episode(b, k * b.planners.size());
    ASSERT_EQ(ea.seed, eb.seed) << k;
    EXPECT_EQ(ea.behaviour, eb.behaviour) << k;
    const auto& oa = ea.scenario_def.oncoming;
    const auto& ob = eb.scenario_def.oncoming;
    ASSERT_EQ(oa.size(), ob.size()) << k;
    for (std::size_t i = 0; i < oa.size(); ++i) {
      EXPECT_EQ(oa[i].approach, ob[i].approach);
      EXPECT_EQ(oa[i].intention, ob[i].intention);
      EXPECT_EQ(oa[i].distance_m, ob[i].distance_m);
      EXPECT_EQ(oa[i].speed_mps, ob[i].speed_mps);
      EXPECT_EQ(oa[i].appear_s, ob[i].appear_s);
    }
    EXPECT_EQ(ea.scenario_def.ego.speed_mps, eb.scenario_def.ego.speed_mps);
    if (check) check(ea, eb);
  }
}

TEST(ShippedSweeps, TheStopLineCtpSweepDrawsFullsScenariosWithAFourthCtp) {
  // full_stop_line_ctp.yaml compares ours with the baseline on `full`'s scenarios: the same
  // vehicles, behaviours and seeds, the intersection the same but for a CTP at ratio 0.
  const SweepSpec full = load_sweep_file(std::string(CTP_SOURCE_DIR) + "/data/sweeps/full.yaml");
  const SweepSpec four = load_sweep_file(std::string(CTP_SOURCE_DIR) + "/data/sweeps/full_stop_line_ctp.yaml");
  ASSERT_EQ(four.planners.size(), 3u);
  EXPECT_EQ(four.planners[1].paths, scene::PathFamily::baseline);
  EXPECT_GE(four.oracle_index(), 0);
  expect_same_scenarios(full, four, [](const EpisodeSpec& a, const EpisodeSpec& b) {
    const std::vector<double> ra = a.scenario_def.intersection.paths.ratios;
    std::vector<double> rb = b.scenario_def.intersection.paths.ratios;
    ASSERT_FALSE(rb.empty());
    EXPECT_EQ(rb.front(), 0.0);
    rb.erase(rb.begin());
    EXPECT_EQ(rb, ra);
  });
}

// The shipped sweeps that reproduce the paper state its planner for every planner; the others
// run the default (the comfort profile), but the paper planner's reference row of `stress`.
TEST(ShippedSweeps, TheFilesThatReproduceThePaperStateThePapersPlanner) {
  const std::string dir = std::string(CTP_SOURCE_DIR) + "/data/sweeps/";
  for (const char* name : {"paper", "paper_baselines", "paper_stop_line_ctp", "full_stop_line_ctp", "full_foresight"}) {
    for (const PlannerSpec& p : load_sweep_file(dir + name + ".yaml").planners) {
      EXPECT_EQ(p.profile, std::optional(leftturn::Profile::paper)) << name << ": " << p.name;
    }
  }
  for (const PlannerSpec& p : load_sweep_file(dir + "full.yaml").planners) EXPECT_FALSE(p.profile.has_value()) << p.name;
  for (const PlannerSpec& p : load_sweep_file(dir + "stress.yaml").planners) {
    EXPECT_EQ(p.profile == std::optional(leftturn::Profile::paper), p.name == "ctp_abt") << p.name;
  }
}

TEST(ShippedSweeps, TheRoadGeometryPathSweepsArePaperAndMapsWithTheQuarterCircleFirst) {
  // paper_stop_line_ctp.yaml and maps_stop_line_ctp.yaml: `paper`'s and `maps`' scenarios, the
  // paper's planner with the road-geometry path (ratio 0) before the three CTPs, the baseline path
  // unchanged. `paper` states the paper's planner (the three CTPs); `maps` runs the default, which
  // has the road-geometry path first already.
  const auto candidates = [](const EpisodeSpec& e) { return e.scenario_def.intersection.paths.candidate_ratios(); };
  const SweepSpec paper = load_sweep_file(std::string(CTP_SOURCE_DIR) + "/data/sweeps/paper.yaml");
  const SweepSpec road = load_sweep_file(std::string(CTP_SOURCE_DIR) + "/data/sweeps/paper_stop_line_ctp.yaml");
  EXPECT_EQ(road.planners[1].paths, scene::PathFamily::baseline);
  expect_same_scenarios(paper, road, [&](const EpisodeSpec& a, const EpisodeSpec& b) {
    EXPECT_EQ(candidates(b), (std::vector<double>{0.0, 0.2, 0.4, 0.6}));
    EXPECT_EQ(candidates(a), (std::vector<double>{0.2, 0.4, 0.6}));
  });
  if (const std::string why = ctp::testing::missing_interaction_data({"maps/DR_USA_Intersection_MA.osm"}); !why.empty()) {
    GTEST_SKIP() << why << ": data/sweeps/maps_stop_line_ctp.yaml is not checked";
  }
  const SweepSpec maps = load_sweep_file(std::string(CTP_SOURCE_DIR) + "/data/sweeps/maps.yaml");
  const SweepSpec maps_road = load_sweep_file(std::string(CTP_SOURCE_DIR) + "/data/sweeps/maps_stop_line_ctp.yaml");
  expect_same_scenarios(maps, maps_road, [&](const EpisodeSpec& a, const EpisodeSpec& b) {
    const std::vector<double> ra = candidates(a), rb = candidates(b);
    EXPECT_EQ(rb, ra);
    ASSERT_FALSE(rb.empty());
    EXPECT_EQ(rb.front(), 0.0);
    intersection::PathParams three = a.scenario_def.intersection.paths;  // `maps` with --profile paper
    three.road_geometry_path = false;
    EXPECT_EQ(std::vector<double>(rb.begin() + 1, rb.end()), three.candidate_ratios());
  });
}

TEST(ShippedSweeps, TheForesightSweepDrawsFullsScenariosForOraclesOfLimitedForesight) {
  // full_foresight.yaml: ours, oracles told the intentions from 0, 10, 20 and 30 m before the stop
  // line, and the oracle (the regret reference), on `full`'s scenarios and intersection.
  const SweepSpec full = load_sweep_file(std::string(CTP_SOURCE_DIR) + "/data/sweeps/full.yaml");
  const SweepSpec told = load_sweep_file(std::string(CTP_SOURCE_DIR) + "/data/sweeps/full_foresight.yaml");
  ASSERT_EQ(told.planners.size(), 6u);
  EXPECT_FALSE(told.planners.front().told_within_m.has_value());
  EXPECT_EQ(told.oracle_index(), 5);
  for (std::size_t i = 1; i < 5; ++i) {
    ASSERT_TRUE(told.planners[i].told_within_m.has_value()) << i;
    EXPECT_EQ(*told.planners[i].told_within_m, 10.0 * static_cast<double>(i - 1));
    EXPECT_FALSE(told.planners[i].oracle);
    EXPECT_EQ(told.planners[i].paths, scene::PathFamily::ctp);
  }
  expect_same_scenarios(full, told, [](const EpisodeSpec& a, const EpisodeSpec& b) {
    EXPECT_EQ(a.scenario_def.intersection.paths.ratios, b.scenario_def.intersection.paths.ratios);
    EXPECT_EQ(a.intersection, b.intersection);
  });
}

// The shipped sweep on the INTERACTION MA map (read from $CTP_DATA_DIR or ../shared/data).
TEST(ShippedSweeps, MapsSweepLoadsTheMaMovements) {
  if (const std::string why = ctp::testing::missing_interaction_data({"maps/DR_USA_Intersection_MA.osm"}); !why.empty()) {
    GTEST_SKIP() << why << ": data/sweeps/maps.yaml is not checked";
  }
  const SweepSpec maps = load_sweep_file(std::string(CTP_SOURCE_DIR) + "/data/sweeps/maps.yaml");
  ASSERT_EQ(maps.space.intersections.size(), 3u);
  for (const auto& x : maps.space.intersections) EXPECT_NE(x.site, nullptr);
  EXPECT_EQ(maps.num_episodes(), 540u);
  // The first episode of each movement runs to the goal, safely.
  std::set<std::string> seen;
  for (std::size_t k = 0; k < maps.num_episodes() && seen.size() < 3; ++k) {
    const EpisodeSpec e = make_episode(maps, k);
    if (!seen.insert(e.intersection).second) continue;
    const sim::EpisodeResult r = eval::run_scenario(e.scenario_def);
    EXPECT_EQ(r.metrics.outcome, sim::Outcome::goal) << e.intersection;
    EXPECT_FALSE(r.metrics.too_close) << e.intersection;
  }
  EXPECT_EQ(seen.size(), 3u);
}

TEST(ShippedSweeps, PaperAndFullCoverWhatTheyClaim) {
  const SweepSpec paper = load_sweep_file(std::string(CTP_SOURCE_DIR) + "/data/sweeps/paper.yaml");
  ASSERT_EQ(paper.planners.size(), 2u);
  EXPECT_EQ(paper.planners[0].paths, scene::PathFamily::ctp);
  EXPECT_EQ(paper.planners[1].paths, scene::PathFamily::baseline);
  EXPECT_EQ(paper.space.counts, std::vector<int>{1});
  EXPECT_EQ(paper.space.intentions.size(), 3u);
  EXPECT_GT(paper.base.budget.iterations, 0u);
  const SweepSpec full = load_sweep_file(std::string(CTP_SOURCE_DIR) + "/data/sweeps/full.yaml");
  EXPECT_GE(full.num_episodes(), 2000u);
  ASSERT_EQ(full.planners.size(), 6u);
  EXPECT_GE(full.oracle_index(), 0);
  EXPECT_GT(full.base.budget.iterations, 0u);
  EXPECT_EQ(full.base.budget.time_ms, 0.0);
  std::set<int> kinds;
  for (const auto& p : full.planners) kinds.insert(static_cast<int>(p.kind) * 10 + static_cast<int>(p.solver) * 2 + (p.oracle ? 1 : 0));
  EXPECT_EQ(kinds.size(), 5u);  // the baseline differs from ours by its paths only
  std::set<std::size_t> counts;
  std::set<Variant> behaviours;
  for (std::size_t k = 0; k < full.num_scenarios(); ++k) {
    const EpisodeSpec e = make_episode(full, k * full.planners.size());
    counts.insert(e.scenario_def.oncoming.size());
    behaviours.insert(e.behaviour);
  }
  EXPECT_EQ(counts, (std::set<std::size_t>{1, 2, 3, 4}));
  EXPECT_EQ(behaviours.size(), 5u);
}

TEST(ShippedSweeps, StressCoversWhatItClaims) {
  const SweepSpec st = load_sweep_file(std::string(CTP_SOURCE_DIR) + "/data/sweeps/stress.yaml");
  EXPECT_GE(st.num_episodes(), 5000u);
  EXPECT_GT(st.base.budget.iterations, 0u);
  EXPECT_EQ(st.space.intersections.size(), 3u);
  std::set<std::size_t> counts;
  std::set<Variant> behaviours;
  std::set<std::string> intersections;
  double ego_d[2] = {1e9, 0}, ego_v[2] = {1e9, 0}, v[2] = {1e9, 0};
  for (std::size_t k = 0; k < st.num_scenarios(); ++k) {
    const EpisodeSpec e = make_episode(st, k * st.planners.size());
    counts.insert(e.scenario_def.oncoming.size());
    behaviours.insert(e.behaviour);
    intersections.insert(e.intersection);
    ego_d[0] = std::min(ego_d[0], e.scenario_def.ego.distance_m), ego_d[1] = std::max(ego_d[1], e.scenario_def.ego.distance_m);
    ego_v[0] = std::min(ego_v[0], e.scenario_def.ego.speed_mps), ego_v[1] = std::max(ego_v[1], e.scenario_def.ego.speed_mps);
    v[0] = std::min(v[0], e.scenario_def.oncoming[0].speed_mps), v[1] = std::max(v[1], e.scenario_def.oncoming[0].speed_mps);
  }
  EXPECT_EQ(counts.size(), 8u);
  EXPECT_EQ(behaviours.size(), std::size(kVariantNames));
  EXPECT_EQ(intersections.size(), 3u);
  EXPECT_EQ(ego_d[0], 3.0);
  EXPECT_EQ(ego_d[1], 40.0);
  EXPECT_EQ(ego_v[0], 2.0);
  EXPECT_EQ(ego_v[1], 14.0);
  EXPECT_EQ(v[0], 0.0);
  EXPECT_EQ(v[1], 25.0);
}

}  // namespace
}  // namespace ctp::io
