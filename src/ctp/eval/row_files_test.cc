// The row-file layer of ctp sweep and ctp replay, on constructed rows and files.
#include "ctp/eval/row_files.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "ctp/common/error.h"

namespace ctp::eval {
namespace {

namespace fs = std::filesystem;

const RunWords kWords{"sweep", "scenario", "(planners differ)", "(planners or seed differ)"};

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("ctp_row_files_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string read(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::uint64_t seed_plus(std::uint64_t seed, std::size_t group) { return seed + group; }

TEST(RowFiles, ShardWorkPartitionsTheEpisodesAndSkipsTheDoneOnes) {
  const std::set<std::size_t> done = {0, 3, 7, 8};
  for (std::size_t shards = 1; shards <= 4; ++shards) {
    std::size_t total = 0, skipped = 0;
    std::set<std::size_t> seen;
    for (std::size_t shard = 0; shard < shards; ++shard) {
      const ShardWork w = shard_work(10, shard, shards, done);
      total += w.total;
      skipped += w.skipped;
      EXPECT_EQ(w.total, w.todo.size() + w.skipped);
      for (std::size_t i : w.todo) {
        EXPECT_EQ(i % shards, shard);
        EXPECT_FALSE(done.count(i));
        EXPECT_TRUE(seen.insert(i).second);
      }
    }
    EXPECT_EQ(total, 10u);
    EXPECT_EQ(skipped, done.size());
    EXPECT_EQ(seen.size(), 10u - done.size());
  }
}

TEST(RowFiles, RunRowsAppendsEveryRowOnceAndRethrowsTheFirstFailure) {
  const fs::path d = fresh_dir("run");
  const fs::path csv = d / "rows.csv";
  create_rows_file(csv, "episode");
  std::vector<std::size_t> todo(40);
  for (std::size_t i = 0; i < todo.size(); ++i) todo[i] = 2 * i;
  {
    AppendFile out(csv);
    std::size_t calls = 0;
    const std::size_t n = run_rows(todo, 3, out, [](std::size_t i) { return std::to_string(i); },
                                   [&](std::size_t done, std::size_t total, double) {
                                     ++calls;
                                     EXPECT_EQ(total, 40u);
                                     EXPECT_EQ(done, calls);
                                   });
    out.close();
    EXPECT_EQ(n, 40u);
    EXPECT_EQ(calls, 40u);
  }
  std::istringstream lines(read(csv));
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line, "episode");
  std::multiset<std::size_t> rows;
  while (std::getline(lines, line)) rows.insert(std::stoul(line));
  EXPECT_EQ(rows, std::multiset<std::size_t>(todo.begin(), todo.end()));

  AppendFile out(csv);
  EXPECT_THROW(run_rows(todo, 2, out, [](std::size_t i) -> std::string { if (i == 10) throw std::runtime_error("x"); return "r"; }, {}),
               std::runtime_error);
  out.close();
  fs::remove_all(d);
}

TEST(RowFiles, ACutRowIsCutOffAndTheDescriptionChecked) {
  const fs::path d = fresh_dir("cut");
  const fs::path csv = d / "rows.csv";
  std::ofstream(csv) << "episode\n1\n2\n3";  // the last row cut
  repair_cut_row(csv, 12, "episode");  // up to the last newline
  EXPECT_EQ(read(csv), "episode\n1\n2\n");
  std::ofstream(csv) << "epis";
  repair_cut_row(csv, 0, "episode");
  EXPECT_EQ(read(csv), "episode\n");

  const fs::path json = d / "sweep.json";
  EXPECT_FALSE(check_description("{}\n", json, kWords));
  std::ofstream(json) << "";
  EXPECT_FALSE(check_description("{}\n", json, kWords));  // empty: none
  std::ofstream(json) << "{}\n";
  EXPECT_TRUE(check_description("{}\n", json, kWords));
  try {
    check_description("{\"seed\": 2}\n", json, kWords);
    ADD_FAILURE() << "a different description was taken";
  } catch (const InvalidInputError& e) {
    EXPECT_EQ(std::string(e.what()), json.string() + ": the episodes in this directory come from a different sweep (planners differ); use "
                                                      "another --out");
  }
  fs::remove_all(d);
}

TEST(RowFiles, ShardDescriptionsAndRowPlacesAreChecked) {
  const fs::path d = fresh_dir("merge");
  const std::string text = R"({"episodes": 6, "seed": 10, "planners": [{"name": "a"}, {"name": "b"}]})";
  std::ofstream(d / "one.json") << text;
  std::ofstream(d / "two.json") << text;
  std::ofstream(d / "other.json") << R"({"episodes": 6, "seed": 11, "planners": [{"name": "a"}, {"name": "b"}]})";
  std::ofstream(d / "bad.json") << R"({"episodes": 6})";
  ShardDescriptions s;
  s.add(d / "one.json", kWords);
  s.add(d / "two.json", kWords);
  ASSERT_TRUE(s.first);
  EXPECT_EQ(s.file, (d / "one.json").string());
  EXPECT_EQ(s.first->planners, (std::vector<std::string>{"a", "b"}));
  EXPECT_THROW(s.add(d / "other.json", kWords), InvalidInputError);
  EXPECT_THROW(s.add(d / "bad.json", kWords), InvalidInputError);

  // Every place of the run fits; a change of any one column is named.
  for (std::size_t k = 0; k < 6; ++k) {
    const std::string planner = k % 2 ? "b" : "a";
    const RowPlace p{k, planner, k / 2, 10 + k / 2};
    EXPECT_EQ(shard_row_mismatch(*s.first, p, kWords, seed_plus), "");
    RowPlace q = p;
    q.seed += 1;
    EXPECT_EQ(shard_row_mismatch(*s.first, q, kWords, seed_plus), fmt::format("its seed is {} in the sweep", p.seed));
    q = p;
    q.group += 1;
    EXPECT_EQ(shard_row_mismatch(*s.first, q, kWords, seed_plus), fmt::format("its scenario is {} in the sweep", p.group));
    q = p;
    q.planner = k % 2 ? "a" : "b";
    EXPECT_EQ(shard_row_mismatch(*s.first, q, kWords, seed_plus), fmt::format("its planner is '{}' in the sweep", planner));
  }
  EXPECT_EQ(shard_row_mismatch(*s.first, {6, "a", 3, 13}, kWords, seed_plus), "the sweep has episodes 0 to 5");
  fs::remove_all(d);
}

struct Row {
  std::size_t episode = 0;
  int result = 0;
};

TEST(RowFiles, MergedRowsTakeEachEpisodeOnceAndRefuseAnotherResult) {
  MergedRows<Row> rows;
  const auto same = [](const Row& a, const Row& b) { return a.result == b.result; };
  std::string refused_at;
  const auto refuse = [&](const Row&, const Row&, const std::string& at) {
    refused_at = at;
    throw InvalidInputError("another result");
  };
  rows.add({3, 7}, "f:2", same, refuse);
  rows.add({1, 5}, "f:3", same, refuse);
  rows.add({3, 7}, "g:2", same, refuse);  // a repeat: once
  EXPECT_EQ(rows.size(), 2u);
  EXPECT_THROW(rows.add({3, 8}, "g:3", same, refuse), InvalidInputError);
  EXPECT_EQ(refused_at, "f:2");  // the earlier row's place
  EXPECT_EQ(rows.csv("h", [](const Row& r) { return std::to_string(r.episode) + "," + std::to_string(r.result); }), "h\n1,5\n3,7\n");
}

}  // namespace
}  // namespace ctp::eval
