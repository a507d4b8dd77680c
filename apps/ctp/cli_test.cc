// End-to-end tests of the ctp executable: files written, and bad input giving exit status 2 with
// a one-line message.

#include <gtest/gtest.h>

#include "cli_test_util.h"
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace {

using ctp::clitest::Result;
using ctp::clitest::run;

std::filesystem::path temp_dir(const std::string& name) {
  auto d = std::filesystem::temp_directory_path() / ("ctp_cli_test_" + name);
  std::filesystem::remove_all(d);
  return d;
}

using ctp::clitest::read;

const std::string kData = std::string(CTP_SOURCE_DIR) + "/data/intersections/";

TEST(CliPaths, WritesEveryOutputForEveryShippedIntersection) {
  for (const char* name : {"default", "asymmetric", "left_hand"}) {
    const auto dir = temp_dir(name);
    const Result r = run("paths --intersection " + kData + name + ".yaml --out " + dir.string());
    ASSERT_EQ(r.status, 0) << r.output;
    for (const char* f : {"paths.csv", "zone.json", "paths.svg", "paths.png", "conflicts.csv", "intersection.yaml"}) {
      EXPECT_TRUE(std::filesystem::exists(dir / f)) << name << "/" << f;
    }
    const std::string csv = read(dir / "paths.csv");
    EXPECT_EQ(csv.rfind("path,s_m,x_m,y_m,heading_rad,curvature_1pm\n", 0), 0U);
    for (const char* p : {"\nctp1,", "\nctp2,", "\nctp3,", "\nctp4,", "\nbaseline,", "\noncoming_north_straight,"}) {
      EXPECT_NE(csv.find(p), std::string::npos) << name << " lacks " << p;
    }
    const auto zone = nlohmann::json::parse(read(dir / "zone.json"));
    EXPECT_GT(zone["L_m"].get<double>(), 0.0);
    ASSERT_EQ(zone["ctps"].size(), 4U);  // the road-geometry path and the three CTP paths
    for (const char* pt : {"A", "B", "C", "D", "E"}) EXPECT_EQ(zone["points"][pt].size(), 2U);
  }
}

TEST(CliPaths, DefaultIntersectionIsTheShippedDefaultFile) {
  const auto a = temp_dir("builtin");
  const auto b = temp_dir("file");
  ASSERT_EQ(run("paths --no-png --out " + a.string()).status, 0);
  ASSERT_EQ(run("paths --no-png --intersection " + kData + "default.yaml --out " + b.string()).status, 0);
  EXPECT_EQ(read(a / "paths.csv"), read(b / "paths.csv"));
  EXPECT_EQ(read(a / "zone.json"), read(b / "zone.json"));
}

TEST(CliPaths, RatiosFlagChangesTheCtps) {
  const auto dir = temp_dir("ratios");
  // The paper's geometry (no transitions): R = (1 - c) L; the road-geometry path (c = 0, R = L)
  // comes first by default.
  ASSERT_EQ(run("paths --no-png --ratios 0.1,0.25,0.4,0.55 --transition 0 --out " + dir.string()).status, 0);
  const auto zone = nlohmann::json::parse(read(dir / "zone.json"));
  ASSERT_EQ(zone["ctps"].size(), 5U);
  EXPECT_NEAR(zone["ctps"][0]["radius_m"].get<double>(), 12.75, 1e-9);
  EXPECT_NEAR(zone["ctps"][4]["distance_m"].get<double>(), 0.55 * 12.75, 1e-9);
  EXPECT_NEAR(zone["ctps"][1]["radius_m"].get<double>(), 0.9 * 12.75, 1e-9);
  EXPECT_EQ(zone["ctps"][1]["transition_m"].get<double>(), 0.0);
  // With the comfort profile's transitions the CTPs stay where they are; the arcs tighten, never below the minimum.
  const auto with = temp_dir("ratios_transitions");
  ASSERT_EQ(run("paths --no-png --ratios 0.1,0.25,0.4,0.55 --transition 3 --out " + with.string()).status, 0);
  const auto z2 = nlohmann::json::parse(read(with / "zone.json"));
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_DOUBLE_EQ(z2["ctps"][i]["distance_m"].get<double>(), zone["ctps"][i]["distance_m"].get<double>());
    EXPECT_GT(z2["ctps"][i]["transition_m"].get<double>(), 0.0) << i;
    EXPECT_LT(z2["ctps"][i]["radius_m"].get<double>(), zone["ctps"][i]["radius_m"].get<double>()) << i;
    EXPECT_GE(z2["ctps"][i]["radius_m"].get<double>(), 4.5) << i;
  }
}

TEST(CliPaths, BadInputExitsWithStatusTwoAndOneLine) {
  const auto dir = temp_dir("bad");
  struct Case {
    std::string args;
    std::string expect;
  };
  std::filesystem::create_directories(dir);
  {
    std::ofstream(dir / "typo.yaml") << "arms:\n  north: {lane_widht_m: 3.5}\n";
    std::ofstream(dir / "negative.yaml") << "arms:\n  all: {lane_width_m: -3.5}\n";
    std::ofstream(dir / "small.yaml") << "arms:\n  all: {lanes_in: 1, lanes_out: 1, lane_width_m: 3.0}\nstop_line_setback_m: 0.5\n";
  }
  const Case cases[] = {
      {"paths --ratios 0.2,1.4 --out " + dir.string(), "--ratios: paths.ratios[1] = 1.4: expected in [0, 1)"},
      {"paths --ratios 0.5,0.3 --out " + dir.string(), "strictly increasing"},
      {"paths --ratios 0.2,abc --out " + dir.string(), "'abc' is not a number"},
      {"paths --intersection " + (dir / "typo.yaml").string() + " --out " + dir.string(),
       "typo.yaml:2:11: arms.north.lane_widht_m: unknown field"},
      {"paths --intersection " + (dir / "negative.yaml").string() + " --out " + dir.string(),
       "negative.yaml:2:3: arms.north.lane_width_m = -3.5: expected 2 to 6 m"},
      {"paths --intersection " + (dir / "small.yaml").string() + " --out " + dir.string(),
       "small.yaml: ctp2: radius 4 m is below paths.min_turn_radius_m"},  // geometry errors name the file too (ctp1: the road-geometry path)
      {"paths --min-turn-radius 11 --out " + dir.string(),
       "the default intersection with --min-turn-radius: ctp2: radius 10.2 m is below"},  // ...and the options over it
      {"paths --intersection /nonexistent.yaml --out " + dir.string(), "File does not exist"},
      {"paths", "--out is required"},
      {"frobnicate", "unknown command 'frobnicate'; expected one of"},
      // Not regular files: refused unread (/dev/zero would never end), in one line.
      {"simulate /dev/zero --out " + dir.string(), "/dev/zero: is a character device, not a regular file; expected a YAML file"},
      {"pool /dev/zero", "/dev/zero: is a character device, not a regular file; expected a ctp solve --json report"},
      {"paths --map /dev/zero --out " + dir.string(), "/dev/zero: is a character device, not a regular file; expected the map file"},
      {"solve --problem tiger --solver abt --iterations 10 --runs 2147483647", "--runs must be 1 to 1000000, got 2147483647"},
  };
  for (const Case& c : cases) {
    const Result r = run(c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.expect), std::string::npos) << c.args << "\n" << r.output;
  }
}

}  // namespace

namespace {

TEST(CliSolve, RunsTigerAndWritesJson) {
  const auto dir = temp_dir("solve");
  std::filesystem::create_directories(dir);
  const Result r = run("solve --problem tiger --solver abt --iterations 200 --runs 3 --seed 1 --json " +
                       (dir / "tiger.json").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const auto j = nlohmann::json::parse(read(dir / "tiger.json"));
  EXPECT_FALSE(j.empty());
}

// A report that cannot be written whole (a full disk) is an error naming the file, never exit 0;
// so is a standard output that cannot be written.
TEST(CliSolve, AFullDiskIsAnErrorNamingTheFile) {
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full on this system";
  const std::string args = "solve --problem tiger --solver abt --iterations 50 --runs 2 --seed 1";
  const Result r = run(args + " --json /dev/full");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("ctp: failed: /dev/full: cannot write the file: No space left on device"), std::string::npos) << r.output;
  const int out = std::system(("'" + std::string(CTP_BINARY) + "' " + args + " > /dev/full 2>/dev/null").c_str());
  EXPECT_TRUE(WIFEXITED(out) && WEXITSTATUS(out) == 1) << out;
}

// An output that would replace one of the command's inputs is refused before any work.
TEST(CliPaths, AnOutputOverAnInputIsRefused) {
  const auto dir = temp_dir("own_input");
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(kData + "asymmetric.yaml", dir / "intersection.yaml");
  const std::string before = read(dir / "intersection.yaml");
  const Result r = run("paths --intersection " + (dir / "intersection.yaml").string() + " --out " + dir.string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("its intersection.yaml would overwrite the input " + (dir / "intersection.yaml").string()), std::string::npos)
      << r.output;
  EXPECT_EQ(read(dir / "intersection.yaml"), before);
  EXPECT_FALSE(std::filesystem::exists(dir / "paths.csv"));
}

// Each named option reaches the run: the report gives back the names typed.
TEST(CliSolve, NamedOptionsReachTheReport) {
  const auto dir = temp_dir("solve_named");
  std::filesystem::create_directories(dir);
  const Result r =
      run("solve --problem rocksample:5:3 --solver abt --iterations 50 --runs 1 --max-steps 3 --leaf heuristic "
          "--estimator max --prune every-step --recommendation most-visited --rocksample-heuristic belief-mix "
          "--rocksample-actions preferred-check --json " +
          (dir / "r.json").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const auto j = nlohmann::json::parse(read(dir / "r.json"));
  EXPECT_EQ(j["solver"], "abt");
  const auto& o = j["options"];
  EXPECT_EQ(o["leaf"], "heuristic");
  EXPECT_EQ(o["estimator"], "max");
  EXPECT_EQ(o["prune"], "every-step");
  EXPECT_EQ(o["recommendation"], "most-visited");
  EXPECT_EQ(o["rocksample_heuristic"], "belief-mix");
  EXPECT_EQ(o["rocksample_actions"], "preferred-check");
  EXPECT_EQ(o["tag_heuristic"], "tapir");
}

// The arenas are on 4 KiB pages unless --huge-pages (before or after the command) asks for huge
// ones; the report says which, and the returns at an iteration budget do not depend on it.
TEST(CliSolve, HugePagesAreAskedForOnTheCommandLineAndReported) {
  const auto dir = temp_dir("pages");
  std::filesystem::create_directories(dir);
  const std::string args = "--problem tag --solver abt --iterations 2000 --runs 2 --seed 3 --json ";
  const Result small = run("solve " + args + (dir / "small.json").string());
  ASSERT_EQ(small.status, 0) << small.output;
  EXPECT_NE(small.output.find("4 KiB pages"), std::string::npos) << small.output;
  const Result before = run("--huge-pages solve " + args + (dir / "before.json").string());
  ASSERT_EQ(before.status, 0) << before.output;
  const Result after = run("solve " + args + (dir / "after.json").string() + " --huge-pages");
  ASSERT_EQ(after.status, 0) << after.output;
  EXPECT_NE(after.output.find("huge pages"), std::string::npos) << after.output;
  const auto js = nlohmann::json::parse(read(dir / "small.json"));
  EXPECT_EQ(js.at("arena_pages"), "small");
  for (const char* name : {"before.json", "after.json"}) {
    const auto jh = nlohmann::json::parse(read(dir / name));
    EXPECT_EQ(jh.at("arena_pages"), "huge") << name;
    EXPECT_EQ(jh.at("mean_discounted_return"), js.at("mean_discounted_return")) << name;
  }
  // Iteration-budget reports pool whatever their pages; time-budget figures depend on the pages,
  // so those reports pool only with reports on the same pages. Reports of one seed are the same
  // episodes: pooled, they would count twice.
  ASSERT_EQ(run("solve --problem tag --solver abt --iterations 2000 --runs 2 --seed 5 --huge-pages --json " + (dir / "seed5.json").string()).status, 0);
  EXPECT_EQ(run("pool " + (dir / "small.json").string() + " " + (dir / "seed5.json").string()).status, 0);
  const Result twice = run("pool " + (dir / "small.json").string() + " " + (dir / "after.json").string());
  EXPECT_EQ(twice.status, 2) << twice.output;
  EXPECT_NE(twice.output.find("after.json: has seed 3, as " + (dir / "small.json").string() + " has"), std::string::npos) << twice.output;
  const std::string timed = "--problem tiger --solver abt --step-ms 2 --max-steps 3 --runs 2 --json ";
  ASSERT_EQ(run("solve " + timed + (dir / "t_small.json").string() + " --seed 4").status, 0);
  ASSERT_EQ(run("--huge-pages solve " + timed + (dir / "t_huge.json").string() + " --seed 5").status, 0);
  ASSERT_EQ(run("solve " + timed + (dir / "t_small2.json").string() + " --seed 6").status, 0);
  const Result mixed = run("pool " + (dir / "t_small.json").string() + " " + (dir / "t_huge.json").string());
  EXPECT_EQ(mixed.status, 2) << mixed.output;
  EXPECT_NE(mixed.output.find("arena pages"), std::string::npos) << mixed.output;
  EXPECT_EQ(run("pool " + (dir / "t_small.json").string() + " " + (dir / "t_small2.json").string()).status, 0);
  // A bad value for ctp's own flag says what was expected.
  const Result bad = run("--huge-pages=maybe solve " + args + (dir / "bad.json").string());
  EXPECT_EQ(bad.status, 2) << bad.output;
}

// `ctp pool` pools the per-episode returns of runs that differ only in their seed and run count
// (how the README's 800-run figures are formed), and refuses others.
TEST(CliSolve, RunsOfOneConfigurationPoolAcrossSeeds) {
  const auto dir = temp_dir("pool");
  std::filesystem::create_directories(dir);
  for (const char* seed : {"1", "2"}) {
    const std::string runs = std::string(seed) == "1" ? "3" : "5";
    const Result r = run("solve --problem tiger --solver abt --iterations 100 --runs " + runs + " --seed " + seed + " --json " +
                         (dir / ("tiger" + std::string(seed) + ".json")).string());
    ASSERT_EQ(r.status, 0) << r.output;
  }
  ASSERT_EQ(run("solve --problem tiger --solver abt --iterations 200 --runs 2 --seed 1 --json " + (dir / "other.json").string()).status, 0);
  const Result pooled = run("pool " + (dir / "tiger1.json").string() + " " + (dir / "tiger2.json").string());
  ASSERT_EQ(pooled.status, 0) << pooled.output;
  EXPECT_NE(pooled.output.find("tiger1.json: 3 runs"), std::string::npos) << pooled.output;
  EXPECT_NE(pooled.output.find("pooled: 8 runs, mean discounted return"), std::string::npos) << pooled.output;
  const Result mixed = run("pool " + (dir / "tiger1.json").string() + " " + (dir / "other.json").string());
  EXPECT_EQ(mixed.status, 2) << mixed.output;
  EXPECT_NE(mixed.output.find("in more than its seed and run count"), std::string::npos) << mixed.output;
  std::ofstream(dir / "junk.json") << "{\"runs\": 3}";
  const Result junk = run("pool " + (dir / "junk.json").string());
  EXPECT_EQ(junk.status, 2) << junk.output;
  EXPECT_NE(junk.output.find("junk.json: expected a ctp solve --json report"), std::string::npos) << junk.output;
}

TEST(CliSolve, BadOptionsExitWithStatusTwoAndOneLine) {
  for (const char* args : {"solve --problem nope --solver abt --iterations 10 --runs 1",
                           "solve --problem tag --solver abt --runs 1",
                           "solve --problem tag --solver abt --iterations 0 --runs 1",
                           "solve --problem tag --solver xyz --iterations 10 --runs 1",
                           "solve --problem rocksample:7 --solver abt --iterations 10 --runs 1"}) {
    const Result r = run(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.output;
    std::string out = r.output;
    while (!out.empty() && out.back() == '\n') out.pop_back();
    EXPECT_FALSE(out.empty()) << args;
  }
}

// A value of the wrong type names the option, what it expects and what it got (CLI11 alone says
// only "Could not convert").
TEST(CliSolve, ConversionErrorsSayWhatWasExpected) {
  const struct {
    const char* args;
    const char* expect;
  } cases[] = {
      {"solve --problem tag --solver abt --iterations 10 --runs abc",
       "--runs: expected a whole number from -2147483648 to 2147483647 in decimal, got 'abc'"},
      {"solve --problem tag --solver abt --iterations 10 --max-depth 1.5", "--max-depth: expected a whole number"},
      {"solve --problem tag --solver abt --iterations 10 --runs 0x10", "--runs: expected a whole number"},
      {"solve --problem tag --solver abt --iterations 10 --runs +5", "--runs: expected a whole number"},
      {"solve --problem tag --solver abt --iterations 10 --runs 99999999999",
       "--runs: expected a whole number from -2147483648"},
      {"simulate " CTP_SOURCE_DIR "/data/scenarios/going_straight.yaml --out x --step-ms fast",
       "--step-ms: expected a number, got 'fast'"},
      {"simulate " CTP_SOURCE_DIR "/data/scenarios/going_straight.yaml --out x --no-figures=maybe",
       "--no-figures: expected"},
      {"solve --problem tag --solver pomcp --iterations 10 --estimator max",
       "are ABT's; --solver pomcp does not use them"},
      // Names are spelt exactly as listed.
      {"solve --problem tag --solver ABT --iterations 10", "--solver: expected abt or pomcp, got 'ABT'"},
      {"solve --problem tag --solver abt --iterations 10 --leaf oracle",
       "--leaf: expected heuristic or rollout, got 'oracle'"},
      {"solve --problem rocksample:5:3 --solver abt --iterations 10 --rocksample-heuristic belief-checks",
       "--rocksample-heuristic: expected mdp, exit, belief, belief-mix or belief-check, got 'belief-checks'"},
      {"solve --problem tag --solver abt --iterations 10 --prune every_step",
       "--prune: expected incremental, amortised, every-step or never"},
      {"simulate " CTP_SOURCE_DIR "/data/scenarios/going_straight.yaml --out x --paths ctp1",
       "--paths: expected ctp, baseline or stop_line, got 'ctp1'"},
  };
  for (const auto& c : cases) {
    const Result r = run(c.args);
    EXPECT_EQ(r.status, 2) << c.args << r.output;
    EXPECT_NE(r.output.find(c.expect), std::string::npos) << c.args << r.output;
  }
  // Whole numbers are decimal as typed (CLI11 alone reads a leading 0 as octal: 010 -> 8, 09 fails).
  const Result r = run("solve --problem tiger --solver abt --iterations 010 --runs 02 --seed 09 --max-steps 2");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("budget 10 iterations  runs 2  seed 9"), std::string::npos) << r.output;
}

}  // namespace

namespace {

TEST(CliSimulate, WritesStepsSummaryAndFigures) {
  const auto dir = temp_dir("simulate");
  const Result r = run("simulate " + std::string(CTP_SOURCE_DIR) + "/data/scenarios/turning_right_fast.yaml --iterations 200 --out " +
                       dir.string());
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* f : {"steps.csv", "summary.json", "trajectory.png", "belief.png", "speed.png"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  }
  const auto j = nlohmann::json::parse(read(dir / "summary.json"));
  EXPECT_EQ(j["outcome"], "goal");
  EXPECT_FALSE(j["closer_than_safe_distance"].get<bool>());
  EXPECT_EQ(j["parameters"]["planner"]["budget"]["iterations"], 200);
  EXPECT_EQ(j["parameters"]["planner"]["commit_min_belief"], 0.9);
  EXPECT_EQ(j["parameters"]["planner"]["safety_shield"], true);
  EXPECT_TRUE(j["parameters"]["planner"]["told_within_m"].is_null());
  EXPECT_EQ(j["parameters"]["planner"]["abt"]["estimator"], "mean");
  EXPECT_EQ(j["parameters"]["planner"]["abt"]["recommendation"], "best-mean");
  const std::string csv = read(dir / "steps.csv");
  EXPECT_EQ(csv.rfind("t_s,ego_x_m,ego_y_m,ego_s_m,ego_v_mps,ego_a_mps2,turn,path,march_ratio,planning_ms,iterations,fallback,shielded,safe_share,search_a_mps2,search_turn,emergency_brake,override,o0_present", 0), 0U);
  // Comfort against nuPlan's bounds, emergency braking and the safety layer's rules.
  EXPECT_TRUE(j["comfort"]["comfortable"].is_boolean());
  EXPECT_EQ(j["comfort"]["bounds"]["lon_jerk_mps3"], 4.13);
  EXPECT_TRUE(j["emergency_brakes"].is_number_integer());
  for (const char* rule : {"unsafe", "keep_options", "clear_region", "emergency", "best_share", "fallback"}) {
    EXPECT_TRUE(j["overrides"][rule].is_number_integer()) << rule;
  }
  EXPECT_EQ(read(dir / "trajectory.csv").rfind("t_s,x_m,y_m,heading_rad,v_mps,lon_accel_mps2,lat_accel_mps2,lon_jerk_mps3", 0), 0U);
}

// The comfort profile, by flag: jerk-limited motion, accelerations -4 to 2 m/s^2, clothoid transitions.
TEST(CliSimulate, TheComfortProfileIsOneFlag) {
  const auto dir = temp_dir("simulate_comfort");
  const Result r = run("simulate " + std::string(CTP_SOURCE_DIR) + "/data/scenarios/no_traffic.yaml --iterations 100 --no-figures --profile comfort --out " +
                       dir.string());
  ASSERT_EQ(r.status, 0) << r.output;
  const auto j = nlohmann::json::parse(read(dir / "summary.json"));
  EXPECT_EQ(j["parameters"]["planner"]["model"]["accelerations_mps2"].size(), 7U);
  EXPECT_EQ(j["parameters"]["planner"]["model"]["jerk_mps3"], 4.0);
  EXPECT_TRUE(j["comfort"]["comfortable"].get<bool>()) << j["comfort"].dump();  // no traffic: within every bound
  EXPECT_EQ(run("simulate " + std::string(CTP_SOURCE_DIR) + "/data/scenarios/no_traffic.yaml --profile gentle --out " + dir.string()).status, 2);
}

// Fig. 7 and 8: both planners under each set of assumptions, one figure and its table (a small
// budget: the command's output, not its figures, is checked here).
TEST(CliPaperFigures, WritesTheFigureAndTheTableOfGains) {
  const auto dir = temp_dir("paper_figures");
  const Result r = run("paper-figures " + std::string(CTP_SOURCE_DIR) + "/data/scenarios/going_straight.yaml --iterations 50 --seeds 1 --out " +
                       dir.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(dir / "fig7_8.png"));
  const std::string md = read(dir / "paper_figures.md");
  for (const char* a : {"| paper (", "| paper_curve (", "| ours ("}) EXPECT_NE(md.find(a), std::string::npos) << a << "\n" << md;
  EXPECT_NE(md.find("What each assumption is worth"), std::string::npos) << md;
  EXPECT_NE(md.find("| stop-line baseline s |"), std::string::npos) << md;  // the paper's own baseline beside ours
  EXPECT_NE(md.find(" / 1 / 1 of 1 |"), std::string::npos) << md;           // every planner passed
  EXPECT_EQ(run("paper-figures --seeds 0 --out " + dir.string()).status, 2);
}

// A sweep's episode seeds use 63 bits (episodes.csv); a scenario file takes any of them back.
TEST(CliSimulate, TakesBackA63BitEpisodeSeed) {
  const auto dir = temp_dir("simulate_seed");
  std::filesystem::create_directories(dir);
  const auto file = dir / "seed.yaml";
  std::ofstream(file) << "name: seed\nrun: {seed: 9223372036854775807}\n";
  const Result r = run("simulate " + file.string() + " --iterations 50 --no-figures --out " + (dir / "out").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const auto j = nlohmann::json::parse(read(dir / "out" / "summary.json"));
  EXPECT_EQ(j["parameters"]["run"]["seed"].get<std::uint64_t>(), 9223372036854775807ULL);
}

TEST(CliSimulate, BadScenariosExitWithStatusTwo) {
  const auto dir = temp_dir("simulate_bad");
  std::filesystem::create_directories(dir);
  struct Case {
    std::string text;
    std::string expect;
  };
  const Case cases[] = {
      {"ego: {speed: 3}\n", "ego.speed: unknown field"},
      {"oncoming:\n  - {approach: south}\n", "the ego's own approach"},
      {"oncoming:\n  - {intention: sideways}\n", "oncoming[0].intention: 'sideways'; expected left, straight or right"},
      {"oncoming:\n  - {speed_mps: 40}\n", "expected 0 to 25"},
      {"planner: {solver: dqn}\n", "'dqn'; expected abt or pomcp"},
      {"planner: {budget: {iterations: 0}}\n", "planner.budget: set iterations > 0 or time_ms > 0"},
      {"planner: {model: {discount: 2}}\n", "planner.model.discount = 2: expected in (0, 1]"},
      {"planner: {commit_min_belief: 1.5}\n", "planner.commit_min_belief = 1.5: expected 0 to 1"},
      {"planner: {shield_min_prob: -0.1}\n", "planner.shield_min_prob = -0.1: expected in [0, 1)"},
      {"planner: {shield_hypotheses: -1}\n", "planner.shield_hypotheses = -1: expected 0 to 729"},
      {"planner: {shield_slowing_mps2: -1}\n", "planner.shield_slowing_mps2 = -1: expected 0 to 10 m/s^2"},
      {"planner: {oracle: maybe}\n", "oracle"},
      {"planner: {told_within_m: -2}\n", "planner.told_within_m = -2: expected 0 to 1000 m"},
      {"planner: {oracle: true, told_within_m: 10}\n", "planner.told_within_m: an oracle is told every intention already"},
      {"planner: {commit_tolerance: -1}\n", "planner.commit_tolerance = -1: expected >= 0 (reward units)"},
      {"planner: {abt: {estimator: median}}\n", "planner.abt.estimator: 'median'; expected max or mean"},
      {"planner: {abt: {recommendation: robust}}\n", "'robust'; expected best-mean or most-visited"},
      {"planner: {pomcp: {estimator: max}}\n", "estimator: unknown field"},
      {"intersection: missing.yaml\n", "does not exist"},
      {"ego: {distance_m: 20.0, speed_mps: 6.0, distance_m: 5}\n", "ego.distance_m: field given twice"},
      {"? [a, b]\n: 1\n", "expected a field name"},
      {"planner: {budget: {time_ms: 1.0e300}}\n", "planner.budget.time_ms = 1e+300: expected 0 to 86400000 ms"},
      {"run: {physics_step_s: 1.0e-9}\n", "run.physics_step_s = 1e-09: expected 0.001 to 0.5 s"},
      {"run: {time_limit_s: 1.0e9}\n", "run.time_limit_s = 1e+09: expected in (0, 3600] s"},
      {"ego: {distance_m: 1.0e308}\n", "ego.distance_m = 1e+308: expected 0 to 1000 m"},
      {"oncoming:\n  - {change_to: left}\n", "change_at_s and change_to: give both"},
      {"oncoming:\n  - {change_at_s: 1.0}\n", "change_at_s and change_to: give both"},
      {"oncoming:\n  - {change_at_s: -5, change_to: left}\n", "oncoming[0].change_at_s = -5: expected 0 to 3600 s"},
      {"oncoming:\n  - {intention: left, change_at_s: 1, change_to: left}\n", "expected an intention other than the vehicle's own"},
      {"oncoming:\n  -\n", "oncoming[0]: an empty list item; expected a vehicle's fields"},
      {"run: {seed: -1}\n", "run.seed: expected a non-negative integer"},
      {"run: {seed: 18446744073709551616}\n", "run.seed: expected a non-negative integer"},
  };
  int i = 0;
  for (const Case& c : cases) {
    const auto file = dir / ("bad" + std::to_string(i++) + ".yaml");
    std::ofstream(file) << c.text;
    const Result r = run("simulate " + file.string() + " --out " + (dir / "out").string());
    EXPECT_EQ(r.status, 2) << c.text << r.output;
    EXPECT_NE(r.output.find(c.expect), std::string::npos) << c.text << r.output;
  }
  // Options of unsigned type refuse what would wrap to 2^64 - 1 (a budget that never ends), and
  // a time budget beyond a day is refused rather than overflowing the deadline (0 iterations).
  const auto good = dir / "good.yaml";
  std::ofstream(good) << "name: ok\n";
  for (const std::string opts : {"--iterations -1", "--iterations 99999999999999999999999", "--seed -1",
                                 "--iterations 12abc", "--step-ms 1e300", "--step-ms inf"}) {
    const Result r = run("simulate " + good.string() + " --out " + (dir / "out").string() + " --no-figures " + opts);
    EXPECT_EQ(r.status, 2) << opts << r.output;
    EXPECT_TRUE(r.output.find("expected a whole number") != std::string::npos ||
                r.output.find("--step-ms: budget.time_ms = ") != std::string::npos)
        << opts << r.output;
  }
  // An output file that cannot be written is the user's path: exit 2, with the reason.
  const auto blocked = dir / "blocked";
  std::filesystem::create_directories(blocked / "steps.csv");
  const Result w = run("simulate " + good.string() + " --out " + blocked.string() + " --no-figures --iterations 20");
  EXPECT_EQ(w.status, 2) << w.output;
  EXPECT_NE(w.output.find("steps.csv: cannot write the file: it is a directory"), std::string::npos) << w.output;
}

// Numbers out of an option's range are refused, not wrapped or taken as infinite.
TEST(CliSolve, OutOfRangeNumbersExitWithStatusTwo) {
  for (const std::string opts : {"--iterations -1", "--seed -5"}) {
    const Result r = run("solve --problem tiger --solver abt --runs 1 " + opts);
    EXPECT_EQ(r.status, 2) << opts << r.output;
    EXPECT_NE(r.output.find("expected a whole number"), std::string::npos) << opts << r.output;
  }
  for (const std::string opts : {"--ucb-c -5", "--ucb-c nan", "--ucb-c inf", "--tag-heuristic-steps -1"}) {
    const Result r = run("solve --problem tag --solver abt --runs 1 --iterations 10 " + opts);
    EXPECT_EQ(r.status, 2) << opts << r.output;
    EXPECT_NE(r.output.find("expected a number from"), std::string::npos) << opts << r.output;
  }
  const Result steps = run("solve --problem tiger --solver abt --runs 1 --iterations 10 --max-steps 2000000000");
  EXPECT_EQ(steps.status, 2) << steps.output;
  EXPECT_NE(steps.output.find("--max-steps must be 0"), std::string::npos) << steps.output;
}

// The reference tables of docs/scenarios.md are `ctp params` as it is now: a changed declaration
// fails this test until `bash scripts/update_param_docs.sh` rewrites them.
TEST(CliParams, TheDocsHoldTheCurrentParameterReference) {
  const Result r = run("params");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("| `planner.model.step_s` | s | 0.5 | 0.01 to 5 |"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("| `planners[].gap_s` | s | 4.5 |"), std::string::npos);
  EXPECT_NE(r.output.find("| `arms.<arm>.lane_width_m` | m | 3.5 | 2 to 6 |"), std::string::npos);
  const std::string doc = read(std::filesystem::path(CTP_SOURCE_DIR) / "docs" / "scenarios.md");
  const std::string begin = "<!-- ctp params: begin -->\n", end = "<!-- ctp params: end -->";
  const auto a = doc.find(begin), b = doc.find(end);
  ASSERT_NE(a, std::string::npos);
  ASSERT_NE(b, std::string::npos);
  std::string tables = r.output;
  while (!tables.empty() && tables.back() == '\n') tables.pop_back();
  EXPECT_EQ(doc.substr(a + begin.size(), b - a - begin.size()), tables + "\n\n")
      << "docs/scenarios.md is stale: run bash scripts/update_param_docs.sh";
}

TEST(Cli, AnUnknownCommandListsTheKnownOnes) {
  const Result r = run("frobnicate");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("unknown command 'frobnicate'; expected one of: paths, simulate, solve"), std::string::npos) << r.output;
}

}  // namespace
