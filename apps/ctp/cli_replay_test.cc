// End-to-end tests of replay.html (ctp simulate, ctp sweep --episode K --out DIR) and of the links
// from a sweep's summary.md to its episodes' viewers. The page in a real browser:
// scripts/check_replay_viewer.py (test Replay.Browser).

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_test_util.h"

namespace {

namespace fs = std::filesystem;

using ctp::clitest::read;
using ctp::clitest::Result;
using ctp::clitest::run;

fs::path temp_dir(const std::string& name) {
  auto d = fs::temp_directory_path() / ("ctp_cli_replay_test_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

/// The episode data inline in the page.
nlohmann::json page_data(const std::string& html) {
  const std::string open = "const DATA = ";
  const auto a = html.find(open);
  const auto b = html.find(";\n", a);
  if (a == std::string::npos || b == std::string::npos) return nullptr;
  return nlohmann::json::parse(html.substr(a + open.size(), b - a - open.size()));
}

std::vector<std::vector<std::string>> csv_rows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells(1);
    for (char c : line) {
      if (c == ',') {
        cells.emplace_back();
      } else {
        cells.back().push_back(c);
      }
    }
    rows.push_back(cells);
  }
  return rows;
}

// The longest episode a scenario runs (its 40 s time limit) with the most vehicles a scenario
// holds: the page stays under 2 MB, needs nothing from the network, and holds every step with
// the positions of steps.csv.
TEST(CliReplay, AFortySecondEpisodeWithEightVehiclesIsOneSmallSelfContainedPage) {
  const fs::path d = temp_dir("forty");
  std::string yaml = "name: forty_seconds\nintersection: " + std::string(CTP_SOURCE_DIR) +
                     "/data/intersections/default.yaml\nego: {distance_m: 600, speed_mps: 0}\noncoming:\n";
  for (int i = 0; i < 8; ++i) {
    const char* arm = i % 2 == 0 ? "north" : "west";
    yaml += "  - {approach: " + std::string(arm) + ", lane: " + std::to_string(i % 4 / 2) + ", intention: straight, distance_m: " +
            std::to_string(20 + 12 * (i / 2)) + ", speed_mps: 6}\n";
  }
  yaml += "planner: {budget: {iterations: 20}}\nrun: {seed: 3, time_limit_s: 40}\n";
  std::ofstream(d / "forty.yaml") << yaml;
  const Result r = run("simulate " + (d / "forty.yaml").string() + " --out " + (d / "out").string() + " --no-figures");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("replay.html"), std::string::npos) << r.output;
  const std::string html = read(d / "out" / "replay.html");
  const auto size = fs::file_size(d / "out" / "replay.html");
  EXPECT_LT(size, 2u * 1024 * 1024);
  for (const char* fetch : {"http://", "https://", "<link", " src=", "import(", "fetch("}) {
    EXPECT_EQ(html.find(fetch), std::string::npos) << "the page refers to something outside it: " << fetch;
  }
  const nlohmann::json data = page_data(html);
  ASSERT_TRUE(data.is_object());
  const auto rows = csv_rows(read(d / "out" / "steps.csv"));
  ASSERT_EQ(data["steps"].size() + 1, rows.size());
  EXPECT_GE(data["steps"].back()["t"].get<double>(), 39.0);
  EXPECT_EQ(data["vehicles"].size(), 8u);
  const auto& header = rows[0];
  const auto col = [&](const std::string& name) { return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin()); };
  for (std::size_t k = 1; k < rows.size(); k += 7) {
    const auto& st = data["steps"][k - 1];
    EXPECT_NEAR(st["ego"][0].get<double>(), std::stod(rows[k][col("ego_x_m")]), 1e-3);
    EXPECT_NEAR(st["ego"][1].get<double>(), std::stod(rows[k][col("ego_y_m")]), 1e-3);
    EXPECT_NEAR(st["vehicles"][7][1].get<double>(), std::stod(rows[k][col("o7_x_m")]), 1e-3);
    EXPECT_EQ(st["vehicles"][7][0].get<int>(), std::stoi(rows[k][col("o7_present")]));
  }
  std::cout << "replay.html of a " << data["steps"].back()["t"].get<double>() << " s episode with 8 vehicles: " << size << " bytes\n";
}

TEST(CliReplay, TheRootActionValuesOfEachStepAreInThePage) {
  const fs::path d = temp_dir("root");
  const Result r = run("simulate " + std::string(CTP_SOURCE_DIR) + "/data/scenarios/default.yaml --iterations 200 --no-figures --out " +
                       (d / "out").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json data = page_data(read(d / "out" / "replay.html"));
  ASSERT_TRUE(data.is_object());
  ASSERT_FALSE(data["steps"].empty());
  std::uint64_t visits = 0;
  bool chosen_listed = false;
  const auto& first = data["steps"][0];
  for (const auto& a : first["root"]) {
    visits += a[2].get<std::uint64_t>();
    chosen_listed |= a[0] == first["search"][0] && a[1] == first["search"][1];
  }
  EXPECT_GT(visits, 0u);
  EXPECT_LE(visits, 200u);
  EXPECT_TRUE(chosen_listed) << first.dump();
  EXPECT_EQ(data["ego_paths"].size(), 4u);  // the road-geometry path and the three CTP paths (default.yaml runs the default)
  EXPECT_FALSE(data["vehicles"][0]["conflicts"].empty());
}

// A sweep's summary.md links the viewers written under DIR/episodes/K, after the episode's own run
// and again after the sweep runs (or merges) and rewrites its summary.
TEST(CliReplay, ASweepSummaryLinksTheEpisodeViewersWritten) {
  const fs::path d = temp_dir("links");
  std::ofstream(d / "tiny.yaml") << "name: tiny\nseed: 3\nmode: grid\nplanners:\n  - {name: ctp, kind: pomdp}\n"
                                    "scenarios: {intentions: [straight], speeds_mps: [6, 10]}\n"
                                    "planner: {budget: {iterations: 30}}\nrun: {time_limit_s: 25}\n";
  const std::string sweep = (d / "tiny.yaml").string(), out = (d / "out").string();
  ASSERT_EQ(run("sweep " + sweep + " --out " + out + " --no-figures --quiet").status, 0);
  EXPECT_EQ(read(d / "out" / "summary.md").find("replay.html"), std::string::npos);
  const Result e = run("sweep " + sweep + " --episode 1 --out " + out + "/episodes/1 --no-figures");
  ASSERT_EQ(e.status, 0) << e.output;
  ASSERT_TRUE(fs::exists(d / "out" / "episodes" / "1" / "replay.html"));
  const std::string link = "[episodes/1/replay.html](episodes/1/replay.html)";
  EXPECT_NE(read(d / "out" / "summary.md").find(link), std::string::npos) << read(d / "out" / "summary.md");
  ASSERT_EQ(run("sweep " + sweep + " --out " + out + " --no-figures --quiet").status, 0);
  const std::string md = read(d / "out" / "summary.md");
  EXPECT_NE(md.find(link), std::string::npos) << md;
  EXPECT_EQ(md.find("## Replays"), md.rfind("## Replays"));
  EXPECT_NE(md.find("| 1 | ctp | 1 | "), std::string::npos) << md;
  ASSERT_EQ(run("merge --sweep " + sweep + " " + out + " --out " + out + " --no-figures").status, 0);
  EXPECT_NE(read(d / "out" / "summary.md").find(link), std::string::npos);
}

}  // namespace
