// End-to-end tests of `ctp sweep` and `ctp merge`: outputs, --episode reruns, shards, exit status 2.

#include <gtest/gtest.h>

#include "cli_test_util.h"
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

using ctp::clitest::Result;
using ctp::clitest::run;

fs::path temp_dir(const std::string& name) {
  auto d = fs::temp_directory_path() / ("ctp_cli_sweep_test_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

using ctp::clitest::read;

std::size_t lines(const std::string& s) { return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n')); }

fs::path tiny_sweep(const fs::path& dir) {
  const fs::path f = dir / "tiny.yaml";
  std::ofstream(f) << "name: tiny\nseed: 3\nmode: grid\n"
                      "planners:\n  - {name: ctp, kind: pomdp}\n  - {name: oracle, kind: pomdp, oracle: true}\n"
                      "  - {name: gap, kind: gap_acceptance}\n  - {name: cautious, kind: cautious}\n"
                      "scenarios: {intentions: [straight], speeds_mps: [6, 10]}\n"
                      "planner: {budget: {iterations: 30}}\nrun: {time_limit_s: 25}\n";
  return f;
}

TEST(CliSweep, WritesTheTablesAndFiguresAndResumes) {
  const fs::path d = temp_dir("run");
  const fs::path sweep = tiny_sweep(d);
  const Result r = run("sweep " + sweep.string() + " --out " + (d / "out").string() + " --jobs 2");
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* f : {"episodes.csv", "summary.csv", "summary.md", "ttp_box.png", "outcomes.png", "ttp_vs_speed.png"}) {
    EXPECT_TRUE(fs::exists(d / "out" / f)) << f;
  }
  EXPECT_EQ(lines(read(d / "out" / "episodes.csv")), 9u);  // header + 2 scenarios x 4 planners
  EXPECT_EQ(lines(read(d / "out" / "summary.csv")), 5u);
  const std::string md = read(d / "out" / "summary.md");
  EXPECT_NE(md.find("| cautious |"), std::string::npos);
  EXPECT_NE(md.find("(reference)"), std::string::npos);
  const Result again = run("sweep " + sweep.string() + " --out " + (d / "out").string() + " --quiet");
  ASSERT_EQ(again.status, 0) << again.output;
  EXPECT_NE(again.output.find("ran 0 episodes (8 already done)"), std::string::npos) << again.output;
  EXPECT_EQ(lines(read(d / "out" / "episodes.csv")), 9u);
  // One episode alone gives its row again (up to the planning times, the last four fields but two).
  const Result one = run("sweep " + sweep.string() + " --episode 6");
  ASSERT_EQ(one.status, 0) << one.output;
  const std::string row = one.output.substr(one.output.find('\n') + 1);
  EXPECT_EQ(row.rfind("6,1,gap,", 0), 0u) << row;
  const std::string csv = read(d / "out" / "episodes.csv");
  EXPECT_NE(csv.find(row.substr(0, row.find(",ctp1,") + 6)), std::string::npos) << row;
}

// With a time budget the results depend on the arenas' pages: a rerun on the other kind is
// refused; with an iteration budget it resumes.
TEST(CliSweep, ATimeBudgetSweepResumesOnlyOnTheSamePages) {
  const fs::path d = temp_dir("pages");
  const fs::path timed = d / "timed.yaml";
  std::ofstream(timed) << "name: timed\nseed: 3\nmode: grid\nplanners:\n  - {name: gap, kind: gap_acceptance}\n"
                          "scenarios: {intentions: [straight], speeds_mps: [6]}\n"
                          "planner: {budget: {time_ms: 5}}\nrun: {time_limit_s: 25}\n";
  const std::string out = " --out " + (d / "timed").string() + " --quiet --no-figures";
  ASSERT_EQ(run("sweep " + timed.string() + out).status, 0);
  const Result other = run("--huge-pages sweep " + timed.string() + out);
  EXPECT_EQ(other.status, 2) << other.output;
  EXPECT_NE(other.output.find("different sweep"), std::string::npos) << other.output;
  EXPECT_EQ(run("sweep " + timed.string() + out).status, 0);
  const fs::path sweep = tiny_sweep(d);
  const std::string iter_out = " --out " + (d / "iter").string() + " --quiet --no-figures";
  ASSERT_EQ(run("sweep " + sweep.string() + iter_out).status, 0);
  const Result resumed = run("sweep " + sweep.string() + iter_out + " --huge-pages");
  ASSERT_EQ(resumed.status, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("ran 0 episodes (8 already done)"), std::string::npos) << resumed.output;
}

TEST(CliSweep, OneEpisodeWithOutWritesItsTraceAndSummary) {
  const fs::path d = temp_dir("trace");
  const fs::path sweep = tiny_sweep(d);
  const Result r = run("sweep " + sweep.string() + " --episode 1 --no-figures --out " + (d / "ep1").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string row = r.output.substr(r.output.find('\n') + 1, r.output.find('\n', r.output.find('\n') + 1) - r.output.find('\n') - 1);
  EXPECT_EQ(row.rfind("1,0,oracle,", 0), 0u) << row;
  const std::string steps = read(d / "ep1" / "steps.csv");
  EXPECT_EQ(steps.rfind("t_s,ego_x_m,", 0), 0u);
  // One line per decision: as many as the row's `decisions` field (found by the header printed above the row).
  const auto field = [](const std::string& line, std::size_t k) {
    std::size_t at = 0;
    for (std::size_t i = 0; i < k; ++i) at = line.find(',', at) + 1;
    return line.substr(at, line.find(',', at) - at);
  };
  const std::string header = r.output.substr(0, r.output.find('\n'));
  const std::string before = header.substr(0, header.find(",decisions,"));
  const auto column = static_cast<std::size_t>(std::count(before.begin(), before.end(), ',')) + 1;
  ASSERT_NE(header.find(",decisions,"), std::string::npos) << header;
  EXPECT_EQ(std::to_string(lines(steps) - 1), field(row, column)) << row;
  const std::string summary = read(d / "ep1" / "summary.json");
  for (const char* key : {"\"episode\": 1", "\"planner\": \"oracle\"", "\"sweep\": \"tiny\"", "\"oracle\": true", "\"outcome\""}) {
    EXPECT_NE(summary.find(key), std::string::npos) << key << "\n" << summary;
  }
  EXPECT_FALSE(fs::exists(d / "ep1" / "episodes.csv"));  // a trace, not a sweep directory
}

TEST(CliSweep, ShardsAndMerge) {
  const fs::path d = temp_dir("shards");
  const fs::path sweep = tiny_sweep(d);
  const std::array<fs::path, 3> outs = {d / "s0", d / "s1", d / "s2"};
  for (std::size_t i = 0; i < outs.size(); ++i) {
    const std::string shard = std::to_string(i) + "/3";
    const Result r = run("sweep " + sweep.string() + " --quiet --no-figures --shard " + shard + " --out " + outs[i].string());
    ASSERT_EQ(r.status, 0) << r.output;
  }
  const Result m = run("merge " + (d / "s0").string() + " " + (d / "s1").string() + " " + (d / "s2").string() + " --out " +
                       (d / "all").string());
  ASSERT_EQ(m.status, 0) << m.output;
  EXPECT_NE(m.output.find("merged 8 of 8 episodes from 3 shard(s)"), std::string::npos) << m.output;
  EXPECT_EQ(lines(read(d / "all" / "episodes.csv")), 9u);
  EXPECT_EQ(read(d / "all" / "sweep.json"), read(d / "s0" / "sweep.json"));
  // Shards missing: the merge says how many of the sweep's episodes it has, and warns.
  const Result part = run("merge " + (d / "s0").string() + " " + (d / "s1").string() + " --no-figures --out " + (d / "part").string());
  ASSERT_EQ(part.status, 0) << part.output;
  EXPECT_NE(part.output.find("of 8 episodes from 2 shard(s)"), std::string::npos) << part.output;
  EXPECT_NE(part.output.find("episode(s) missing"), std::string::npos) << part.output;
  // A shard of another sweep (another seed) is refused: its episodes met other worlds.
  std::string text = read(sweep);
  text.replace(text.find("seed: 3"), 7, "seed: 4");
  std::ofstream(d / "other.yaml") << text;
  ASSERT_EQ(run("sweep " + (d / "other.yaml").string() + " --quiet --no-figures --shard 1/3 --out " + (d / "o1").string()).status, 0);
  const Result bad = run("merge " + (d / "s0").string() + " " + (d / "o1").string() + " --out " + (d / "mixed").string());
  EXPECT_EQ(bad.status, 2) << bad.output;
  EXPECT_NE(bad.output.find("this shard comes from a different sweep"), std::string::npos) << bad.output;
}

TEST(CliSweep, BadInputExitsWithStatusTwoAndOneLine) {
  const fs::path d = temp_dir("bad");
  const fs::path sweep = tiny_sweep(d);
  for (const std::string& args : {"--shard 3/3 --out " + (d / "x").string(), "--shard two --out " + (d / "x").string(),
                                  std::string("--episode 99")}) {
    const Result r = run("sweep " + sweep.string() + " " + args);
    EXPECT_EQ(r.status, 2) << args << ": " << r.output;
    EXPECT_EQ(lines(r.output), 1u) << r.output;
  }
  std::ofstream(d / "typo.yaml") << "name: t\nplaners: []\n";
  const Result r = run("sweep " + (d / "typo.yaml").string() + " --out " + (d / "y").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("typo.yaml:2"), std::string::npos) << r.output;
  const Result m = run("merge " + d.string() + " --out " + (d / "z").string());
  EXPECT_EQ(m.status, 2) << m.output;
}

}  // namespace
