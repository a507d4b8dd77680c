// End-to-end tests of `ctp sweep` and `ctp merge`: outputs, --episode reruns, shards, exit status 2.

#include <gtest/gtest.h>

#include "cli_test_util.h"
#include <fcntl.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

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
  const Result m = run("merge --sweep " + sweep.string() + " " + (d / "s0").string() + " " + (d / "s1").string() + " " + (d / "s2").string() + " --out " +
                       (d / "all").string());
  ASSERT_EQ(m.status, 0) << m.output;
  EXPECT_NE(m.output.find("merged 8 of 8 episodes from 3 shard(s)"), std::string::npos) << m.output;
  EXPECT_EQ(lines(read(d / "all" / "episodes.csv")), 9u);
  EXPECT_EQ(read(d / "all" / "sweep.json"), read(d / "s0" / "sweep.json"));
  // Shards missing: the merge says how many of the sweep's episodes it has, and warns.
  const Result part = run("merge --sweep " + sweep.string() + " " + (d / "s0").string() + " " + (d / "s1").string() + " --no-figures --out " + (d / "part").string());
  ASSERT_EQ(part.status, 0) << part.output;
  EXPECT_NE(part.output.find("of 8 episodes from 2 shard(s)"), std::string::npos) << part.output;
  EXPECT_NE(part.output.find("episode(s) missing"), std::string::npos) << part.output;
  // A shard of another sweep (another seed) is refused: its episodes met other worlds.
  std::string text = read(sweep);
  text.replace(text.find("seed: 3"), 7, "seed: 4");
  std::ofstream(d / "other.yaml") << text;
  ASSERT_EQ(run("sweep " + (d / "other.yaml").string() + " --quiet --no-figures --shard 1/3 --out " + (d / "o1").string()).status, 0);
  const Result bad = run("merge --sweep " + sweep.string() + " " + (d / "s0").string() + " " + (d / "o1").string() + " --out " + (d / "mixed").string());
  EXPECT_EQ(bad.status, 2) << bad.output;
  EXPECT_NE(bad.output.find((d / "o1" / "sweep.json").string() + ": this shard ran another sweep than " + sweep.string()), std::string::npos) << bad.output;
  // Without the sweep file a merge cannot check the rows: refused, naming the option.
  const Result bare = run("merge " + (d / "s0").string() + " --out " + (d / "bare").string());
  EXPECT_EQ(bare.status, 2) << bare.output;
  EXPECT_NE(bare.output.find("--sweep: required"), std::string::npos) << bare.output;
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
  const Result m = run("merge --sweep " + sweep.string() + " " + d.string() + " --out " + (d / "z").string());
  EXPECT_EQ(m.status, 2) << m.output;
}

/// The lines of `path`'s episodes.csv after the header (whole lines only).
std::vector<std::string> rows_of(const fs::path& dir) {
  std::istringstream in(read(dir / "episodes.csv"));
  std::vector<std::string> out;
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) out.push_back(line);
  return out;
}

/// `row` with another outcome (column 13): the same episode, another result.
std::string with_other_outcome(const std::string& row) {
  std::vector<std::string> cells;  // every cell, the empty last ones too (getline would drop a trailing one)
  for (std::size_t pos = 0;;) {
    const std::size_t comma = row.find(',', pos);
    cells.push_back(row.substr(pos, comma - pos));
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  cells.at(12) = cells.at(12) == "goal" ? "timeout" : "goal";
  std::string out;
  for (const std::string& c : cells) out += (out.empty() ? "" : ",") + c;
  return out;
}

// A resume repairs a cut last row without touching the finished ones; a row written twice
// counts once; rows that contradict each other, or an episode the sweep does not have, are
// refused, naming the file and the episode.
TEST(CliSweep, AResumeRepairsACutRowAndChecksEveryRow) {
  const fs::path d = temp_dir("resume_checks");
  const fs::path sweep = tiny_sweep(d);
  const std::string out = " --quiet --no-figures --out " + (d / "out").string();
  ASSERT_EQ(run("sweep " + sweep.string() + out).status, 0);
  const std::string whole = read(d / "out" / "episodes.csv");
  const std::string kept = whole.substr(0, whole.rfind('\n', whole.size() - 2) + 1);  // all rows but the last
  std::ofstream(d / "out" / "episodes.csv", std::ios::trunc) << kept << "7,1,cautious,cau";
  const Result r = run("sweep " + sweep.string() + out);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("ran 1 episodes (7 already done)"), std::string::npos) << r.output;
  EXPECT_EQ(read(d / "out" / "episodes.csv").substr(0, kept.size()), kept) << "the finished rows, byte for byte";
  EXPECT_EQ(rows_of(d / "out").size(), 8u);
  // A duplicated row (two runs on one folder before it was locked) counts once.
  const std::vector<std::string> rows = rows_of(d / "out");
  std::ofstream(d / "out" / "episodes.csv", std::ios::app) << rows[2] << "\n";
  const Result dup = run("sweep " + sweep.string() + out);
  ASSERT_EQ(dup.status, 0) << dup.output;
  EXPECT_NE(dup.output.find("ran 0 episodes (8 already done)"), std::string::npos) << dup.output;
  EXPECT_NE(read(d / "out" / "summary.md").find("8 episodes of 8."), std::string::npos) << read(d / "out" / "summary.md");
  // Another result for episode 2: refused, naming both lines.
  const std::string other = with_other_outcome(rows[2]);
  std::ofstream(d / "out" / "episodes.csv", std::ios::app) << other << "\n";
  const Result contra = run("sweep " + sweep.string() + out);
  EXPECT_EQ(contra.status, 2) << contra.output;
  EXPECT_NE(contra.output.find("episodes.csv:11: episode 2 has another result here ("), std::string::npos) << contra.output;
  // An episode the sweep does not have.
  std::ofstream(d / "out" / "episodes.csv", std::ios::trunc) << kept << "99" << rows[0].substr(1) << "\n";
  const Result range = run("sweep " + sweep.string() + out);
  EXPECT_EQ(range.status, 2) << range.output;
  EXPECT_NE(range.output.find("episode 99 (ctp, seed"), std::string::npos) << range.output;
  EXPECT_NE(range.output.find("the sweep has episodes 0 to 7"), std::string::npos) << range.output;
}

// A merge refuses shards that give one episode two results, and rows the sweep does not have;
// it names the files and the episode and writes nothing.
TEST(CliSweep, AMergeRefusesContradictionsAndForeignRows) {
  const fs::path d = temp_dir("merge_checks");
  const fs::path sweep = tiny_sweep(d);
  for (const char* s : {"0/2", "1/2"}) {
    const std::string name = std::string("s") + s[0];
    ASSERT_EQ(run("sweep " + sweep.string() + " --quiet --no-figures --shard " + s + " --out " + (d / name).string()).status, 0);
  }
  fs::copy(d / "s0", d / "s0b");
  std::vector<std::string> rows = rows_of(d / "s0");
  // The same rows in two shards agree: merged once.
  const Result same = run("merge --sweep " + sweep.string() + " " + (d / "s0").string() + " " + (d / "s0b").string() + " " + (d / "s1").string() + " --no-figures --out " + (d / "m").string());
  ASSERT_EQ(same.status, 0) << same.output;
  EXPECT_NE(same.output.find("merged 8 of 8 episodes"), std::string::npos) << same.output;
  const std::string changed = with_other_outcome(rows[0]);
  std::ofstream(d / "s0b" / "episodes.csv", std::ios::trunc) << read(d / "s0" / "episodes.csv").substr(0, read(d / "s0" / "episodes.csv").find('\n') + 1) << changed << "\n";
  const Result contra = run("merge --sweep " + sweep.string() + " " + (d / "s0").string() + " " + (d / "s0b").string() + " --out " + (d / "bad").string());
  EXPECT_EQ(contra.status, 2) << contra.output;
  EXPECT_NE(contra.output.find((d / "s0b" / "episodes.csv").string() + ":2: episode 0 has another result here ("), std::string::npos) << contra.output;
  EXPECT_NE(contra.output.find("than in " + (d / "s0" / "episodes.csv").string() + ":2 ("), std::string::npos) << contra.output;
  EXPECT_FALSE(fs::exists(d / "bad")) << "nothing written";
  std::ofstream(d / "s0b" / "episodes.csv", std::ios::app) << "12" << rows[0].substr(1) << "\n";
  const Result foreign = run("merge --sweep " + sweep.string() + " " + (d / "s1").string() + " " + (d / "s0b").string() + " --out " + (d / "bad").string());
  EXPECT_EQ(foreign.status, 2) << foreign.output;
  EXPECT_NE(foreign.output.find("episode 12 (ctp, seed"), std::string::npos) << foreign.output;
  // A row whose scenario column (the oncoming speed, column 10) is not the sweep's own for that
  // episode: refused, naming the file, the line, the episode and the column.
  std::vector<std::string> cells;
  for (std::size_t pos = 0;;) {
    const std::size_t comma = rows[1].find(',', pos);
    cells.push_back(rows[1].substr(pos, comma - pos));
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  const std::string speed = cells.at(9);
  cells.at(9) = "13.5";
  std::string moved;
  for (const std::string& c : cells) moved += (moved.empty() ? "" : ",") + c;
  std::ofstream(d / "s0b" / "episodes.csv", std::ios::trunc) << read(d / "s0" / "episodes.csv").substr(0, read(d / "s0" / "episodes.csv").find('\n') + 1)
                                                              << rows[0] << "\n" << moved << "\n";
  const Result param = run("merge --sweep " + sweep.string() + " " + (d / "s1").string() + " " + (d / "s0b").string() + " --out " + (d / "bad").string());
  EXPECT_EQ(param.status, 2) << param.output;
  EXPECT_EQ(lines(param.output), 1u) << param.output;
  EXPECT_NE(param.output.find((d / "s0b" / "episodes.csv").string() + ":3: episode " + cells[0] + " ("), std::string::npos) << param.output;
  EXPECT_NE(param.output.find("its speed_mps is " + speed + " in the sweep, 13.500 here"), std::string::npos) << param.output;
  EXPECT_FALSE(fs::exists(d / "bad")) << "nothing written";
  // A damaged sweep.json is blamed on its own shard.
  std::ofstream(d / "s1" / "sweep.json", std::ios::trunc) << "{\"episodes\": ";
  const Result damaged = run("merge --sweep " + sweep.string() + " " + (d / "s0").string() + " " + (d / "s1").string() + " --out " + (d / "bad").string());
  EXPECT_EQ(damaged.status, 2) << damaged.output;
  EXPECT_NE(damaged.output.find((d / "s1" / "sweep.json").string() + ": expected a sweep.json"), std::string::npos) << damaged.output;
}

// A folder another command is writing is refused with one line naming it; links inside --out
// are not followed; an output that would replace an input is refused before any work.
TEST(CliSweep, ALockedFolderALinkAndAnOverwrittenInputAreRefused) {
  const fs::path d = temp_dir("refusals");
  const fs::path sweep = tiny_sweep(d);
  fs::create_directories(d / "busy");
  const int fd = ::open((d / "busy" / ".ctp.lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);  // as a running ctp command holds it
  const Result busy = run("sweep " + sweep.string() + " --quiet --no-figures --out " + (d / "busy").string());
  EXPECT_EQ(busy.status, 2) << busy.output;
  EXPECT_EQ(lines(busy.output), 1u) << busy.output;
  EXPECT_NE(busy.output.find("--out " + (d / "busy").string() + ": another ctp command is writing this folder"), std::string::npos) << busy.output;
  ::close(fd);  // the holder ends
  EXPECT_EQ(run("sweep " + sweep.string() + " --quiet --no-figures --out " + (d / "busy").string()).status, 0);
  fs::create_directories(d / "linked");
  fs::create_symlink(d / "elsewhere.md", d / "linked" / "summary.md");
  const Result link = run("sweep " + sweep.string() + " --quiet --no-figures --out " + (d / "linked").string());
  EXPECT_EQ(link.status, 2) << link.output;
  EXPECT_NE(link.output.find((d / "linked" / "summary.md").string() + ": is a symbolic link"), std::string::npos) << link.output;
  EXPECT_FALSE(fs::exists(d / "linked" / "episodes.csv")) << "refused before any work";
  EXPECT_FALSE(fs::exists(d / "elsewhere.md"));
  // Folders: --out a link, and a sweep folder's episodes/ a link: refused in one line, before any work.
  fs::create_directories(d / "real");
  fs::create_symlink(d / "real", d / "out_link");
  const Result dir_link = run("sweep " + sweep.string() + " --quiet --no-figures --out " + (d / "out_link").string());
  EXPECT_EQ(dir_link.status, 2) << dir_link.output;
  EXPECT_EQ(lines(dir_link.output), 1u) << dir_link.output;
  EXPECT_NE(dir_link.output.find("--out " + (d / "out_link").string() + ": is a symbolic link (to "), std::string::npos) << dir_link.output;
  fs::create_symlink(d / "real", d / "busy" / "episodes");
  const Result sub = run("sweep " + sweep.string() + " --episode 1 --no-figures --out " + (d / "busy" / "episodes" / "1").string());
  EXPECT_EQ(sub.status, 2) << sub.output;
  EXPECT_NE(sub.output.find((d / "busy" / "episodes").string() + " is a symbolic link inside the output folder"), std::string::npos) << sub.output;
  EXPECT_TRUE(fs::is_empty(d / "real")) << "nothing written through the links";
  fs::copy_file(sweep, d / "busy" / "summary.md", fs::copy_options::overwrite_existing);
  const Result own = run("sweep " + (d / "busy" / "summary.md").string() + " --quiet --no-figures --out " + (d / "busy").string());
  EXPECT_EQ(own.status, 2) << own.output;
  EXPECT_NE(own.output.find("its summary.md would overwrite the input"), std::string::npos) << own.output;
}

}  // namespace
