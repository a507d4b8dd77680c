// End-to-end tests of `ctp replay` (planners among recorded traffic; not the replay.html viewer,
// cli_replay_test.cc): on a map and tracks the test writes, then on the INTERACTION MA and EP0
// recordings where they are present (skipped, saying so, where not).

#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli_test_util.h"
#include "ctp/common/testing/interaction_data.h"
#include "ctp/interaction/test_fixtures.h"
#include "ctp/maps/test_fixtures.h"

namespace {

using ctp::clitest::read;
using ctp::clitest::Result;
using ctp::clitest::run;
namespace fx = ctp::maps::testing;
namespace tx = ctp::interaction::testing;

const fx::FourWaySpec kSpec{.box_half_m = 10.0};

/// The rows of an episodes.csv, sorted, without the planning times (wall time: they differ between runs).
std::vector<std::string> sorted_rows(const std::filesystem::path& csv) {
  std::stringstream ss(read(csv));
  std::vector<std::string> rows;
  std::vector<bool> timing;  // planning_mean_ms, planning_max_ms: found by the header
  for (std::string line; std::getline(ss, line);) {
    std::stringstream cells(line);
    std::string kept, cell;
    const bool header = timing.empty();
    for (std::size_t k = 0; std::getline(cells, cell, ','); ++k) {
      if (header) timing.push_back(cell.rfind("planning_", 0) == 0);
      if (k >= timing.size() || !timing[k]) kept += cell + ",";
    }
    rows.push_back(kept);
  }
  std::sort(rows.begin(), rows.end());
  return rows;
}

/// A map and two recorded left turns from the south, 12 m apart, with straight traffic from the north.
std::filesystem::path write_scene(const std::string& name) {
  const auto dir = fx::temp_dir(name);
  fx::write_file(dir / "four_way.osm", fx::four_way_osm(kSpec));
  std::vector<ctp::interaction::Track> tracks{tx::left_turn_track(kSpec, {.onset_y_m = -5.0, .speed_mps = 4.0, .start_y_m = -40.0, .end_x_m = -40.0}, 1),
                                              tx::left_turn_track(kSpec, {.onset_y_m = -5.0, .speed_mps = 4.0, .start_y_m = -52.0, .end_x_m = -40.0}, 2)};
  fx::write_file(dir / "vehicle_tracks_000.csv", tx::tracks_csv(tracks));
  return dir;
}

TEST(CliTrafficReplay, RunsResumesShardsAndMerges) {
  const auto dir = write_scene("cli_traffic_replay");
  const std::string common = "replay --map " + (dir / "four_way.osm").string() + " --tracks " + (dir / "vehicle_tracks_000.csv").string() +
                             " --planners ours,gap_acceptance --iterations 30 --quiet";
  Result r = run(common + " --out " + (dir / "all").string() + " --jobs 2");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(sorted_rows(dir / "all" / "episodes.csv").size(), 5u);  // header and 2 drivers x 2 planners
  const std::string md = read(dir / "all" / "summary.md");
  EXPECT_NE(md.find("| human (recorded) | N>W | recorded_turn | 2 | 2 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| ours | N>W | recorded_turn | 2 |"), std::string::npos) << md;
  EXPECT_TRUE(std::filesystem::exists(dir / "all" / "unclassified.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir / "all" / "time_to_pass.png"));
  r = run(common + " --out " + (dir / "all").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("ran 0 episodes (4 already done)"), std::string::npos) << r.output;
  for (const char* s : {"0/2", "1/2"}) {
    r = run(common + " --shard " + s + " --no-figures --out " + (dir / ("shard" + std::string(1, s[0]))).string());
    ASSERT_EQ(r.status, 0) << r.output;
  }
  r = run("merge " + (dir / "shard0").string() + " " + (dir / "shard1").string() + " --no-figures --out " + (dir / "merged").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(sorted_rows(dir / "merged" / "episodes.csv"), sorted_rows(dir / "all" / "episodes.csv"));
  r = run(common + " --episode 1 --out " + (dir / "one").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(read(dir / "one" / "steps.csv").find(",recorded,2,"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir / "one" / "trajectory.png"));
}

/// A straight track at constant speed in the map frame of kSpec's crossing (local coordinates).
ctp::interaction::Track local_line(std::int64_t id, ctp::geometry::Vec2 start, ctp::geometry::Vec2 velocity, int first_frame, int frames) {
  ctp::interaction::Track t;
  t.file = "synthetic";
  t.track_id = id;
  t.agent_type = "car";
  t.length_m = 4.5;
  t.width_m = 1.8;
  for (int k = 0; k < frames; ++k) {
    ctp::interaction::TrackSample s;
    s.frame_id = first_frame + k;
    s.timestamp_ms = 100 * s.frame_id;
    s.position = fx::to_map(kSpec, start + velocity * (0.1 * k));
    s.velocity = velocity;
    s.psi_rad = std::atan2(velocity.y, velocity.x);
    t.samples.push_back(s);
  }
  return t;
}

// Inserted egos beside a recorded turn: one recorded left turn from the south, three southbound
// (oncoming) vehicles at about 26, 56 and 86 s, a car parked down the east exit for the whole file.
TEST(CliTrafficReplay, InsertedEpisodesRunResumeAndAreSummarizedApart) {
  const auto dir = fx::temp_dir("cli_traffic_replay_inserted");
  fx::write_file(dir / "four_way.osm", fx::four_way_osm(kSpec));
  std::vector<ctp::interaction::Track> tracks{tx::left_turn_track(kSpec, {.onset_y_m = -5.0, .speed_mps = 4.0, .start_y_m = -40.0, .end_x_m = -40.0}, 1),
                                              local_line(2, {40.0, -1.75}, {0.01, 0.0}, 0, 1001)};
  for (int i = 0; i < 3; ++i) tracks.push_back(local_line(20 + i, {-1.75, 60.0}, {0.0, -8.0}, 200 + 300 * i, 150));
  fx::write_file(dir / "vehicle_tracks_000.csv", tx::tracks_csv(tracks));
  const std::string common = "replay --map " + (dir / "four_way.osm").string() + " --tracks " + (dir / "vehicle_tracks_000.csv").string() +
                             " --movement 'N>W' --planners gap_acceptance --quiet --no-figures --out " + (dir / "o").string();
  Result r = run(common + " --inserted 2");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("movement N>W: 2 inserted episodes of 3 candidate starts with oncoming or crossing traffic; 0 skipped"), std::string::npos) << r.output;
  const std::vector<std::string> rows = sorted_rows(dir / "o" / "episodes.csv");
  ASSERT_EQ(rows.size(), 4u);  // header, the recorded turn, two inserted
  EXPECT_EQ(std::count_if(rows.begin(), rows.end(), [](const std::string& x) { return x.find(",inserted,gap_acceptance,") != std::string::npos; }), 2);
  EXPECT_EQ(std::count_if(rows.begin(), rows.end(), [](const std::string& x) { return x.find(",recorded_turn,") != std::string::npos; }), 1);
  const std::string md = read(dir / "o" / "summary.md");
  EXPECT_NE(md.find("| human (recorded) | all | all | 1 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| gap_acceptance | all | inserted | 2 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| gap_acceptance | all | recorded_turn | 1 |"), std::string::npos) << md;
  const std::string json = read(dir / "o" / "replay.json");
  EXPECT_NE(json.find("\"inserted_per_movement\": 2"), std::string::npos) << json;
  EXPECT_NE(json.find("\"oncoming\""), std::string::npos) << json;
  r = run(common + " --inserted 2");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("ran 0 episodes (3 already done)"), std::string::npos) << r.output;
  r = run(common + " --inserted 3");  // another episode list: refused before anything is touched
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("replay.json: the episodes in this directory come from a different replay"), std::string::npos) << r.output;
  // In shards, merged: the same rows.
  const std::string base = common.substr(0, common.rfind(" --out "));
  for (const char* sh : {"0/2", "1/2"}) {
    r = run(base + " --inserted 2 --shard " + sh + " --out " + (dir / ("s" + std::string(1, sh[0]))).string());
    ASSERT_EQ(r.status, 0) << r.output;
  }
  r = run("merge " + (dir / "s0").string() + " " + (dir / "s1").string() + " --no-figures --out " + (dir / "m").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(sorted_rows(dir / "m" / "episodes.csv"), rows);
}

TEST(CliTrafficReplay, RefusesAMovementDrivenTheWrongWayInOneLine) {
  const auto dir = fx::temp_dir("cli_traffic_replay_wrong_way");
  fx::write_file(dir / "four_way.osm", fx::four_way_osm(kSpec));
  // Traffic leaves the junction southwards on the northbound lane the S approach's movement starts on.
  std::vector<ctp::interaction::Track> tracks;
  for (int i = 0; i < 3; ++i) {
    ctp::interaction::Track t;
    t.file = "synthetic";
    t.track_id = 10 + i;
    t.agent_type = "car";
    t.length_m = 4.5;
    t.width_m = 1.8;
    for (int k = 0; k < 60; ++k) {
      ctp::interaction::TrackSample s;
      s.frame_id = 1 + 100 * i + k;
      s.timestamp_ms = 100 * s.frame_id;
      s.position = fx::to_map(kSpec, {1.75, -12.0 - 0.6 * k});
      s.velocity = {0.0, -6.0};
      s.psi_rad = -std::numbers::pi / 2;
      t.samples.push_back(s);
    }
    tracks.push_back(t);
  }
  fx::write_file(dir / "vehicle_tracks_000.csv", tx::tracks_csv(tracks));
  const Result r = run("replay --map " + (dir / "four_way.osm").string() + " --tracks " + (dir / "vehicle_tracks_000.csv").string() +
                       " --movement 'N>W' --out " + (dir / "o").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("movement N>W is refused: recorded traffic drives its entry lane the other way"), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
}

TEST(CliTrafficReplay, RecordedMaAndEp0) {
  const auto root = ctp::testing::interaction_data_dir();
  if (const std::string why = ctp::testing::missing_interaction_data({"maps/DR_USA_Intersection_MA.osm", "maps/DR_USA_Intersection_EP0.osm"});
      !why.empty()) {
    GTEST_SKIP() << why;
  }
  const auto out = fx::temp_dir("cli_traffic_replay_recorded");
  struct Case {
    std::string map, file, movement, agents;
    std::size_t drivers;
  };
  // The two recorded N>W turns of MA's first file (reactive), the five ix1:E>N turns of EP0's (log).
  for (const Case& c : {Case{"MA", "vehicle_tracks_000.csv", "N>W", "reactive", 2}, Case{"EP0", "vehicle_tracks_000.csv", "ix1:E>N", "log", 5}}) {
    const std::string name = "DR_USA_Intersection_" + c.map;
    const Result r = run("replay --map " + (root / "maps" / (name + ".osm")).string() + " --tracks " +
                         (root / "recorded_trackfiles" / name / c.file).string() + " --movement '" + c.movement + "' --agents " + c.agents +
                         " --planners ours,gap_acceptance --iterations 30 --jobs 2 --quiet --no-figures --out " + (out / c.map).string());
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_EQ(sorted_rows(out / c.map / "episodes.csv").size(), 1 + 2 * c.drivers) << r.output;
    EXPECT_NE(r.output.find("| human (recorded) | " + c.movement + " | recorded_turn | " + std::to_string(c.drivers) + " |"), std::string::npos) << r.output;
    // Both approaches are all-way stops: every row says so, and no episode passed the line
    // without its stop (a row whose ego reached the junction has stopped = 1).
    for (const std::string& row : sorted_rows(out / c.map / "episodes.csv")) {
      if (row.rfind("episode,", 0) == 0) continue;  // the header
      EXPECT_NE(row.find(",all_way_stop,"), std::string::npos) << row;
      if (row.find(",goal,") != std::string::npos) {
        EXPECT_NE(row.find(",all_way_stop,1,"), std::string::npos) << row;
      }
    }
  }
}

// EP0's N2>W, a stop sign's approach on which no left turn was recorded: egos inserted among its
// crossing traffic, the same episodes twice (replay.json, the rows), each with the vehicles that
// made its time eligible, none with a human time.
TEST(CliTrafficReplay, RecordedEp0InsertedEpisodesWhereNoLeftTurnWasRecorded) {
  const auto root = ctp::testing::interaction_data_dir();
  if (const std::string why = ctp::testing::missing_interaction_data({"maps/DR_USA_Intersection_EP0.osm"}); !why.empty()) GTEST_SKIP() << why;
  const auto out = fx::temp_dir("cli_traffic_replay_recorded_inserted");
  const std::string name = "DR_USA_Intersection_EP0";
  const std::string args = "replay --map " + (root / "maps" / (name + ".osm")).string() + " --tracks " +
                           (root / "recorded_trackfiles" / name / "vehicle_tracks_000.csv").string() +
                           " --movement 'N2>W' --inserted 3 --planners gap_acceptance --jobs 2 --quiet --no-figures --out ";
  for (const char* d : {"a", "b"}) {
    const Result r = run(args + (out / d).string());
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("movement N2>W: 3 inserted episodes of "), std::string::npos) << r.output;
  }
  EXPECT_EQ(read(out / "a" / "replay.json"), read(out / "b" / "replay.json"));
  EXPECT_EQ(sorted_rows(out / "a" / "episodes.csv"), sorted_rows(out / "b" / "episodes.csv"));
  const std::vector<std::string> rows = sorted_rows(out / "a" / "episodes.csv");
  ASSERT_EQ(rows.size(), 4u);
  for (std::size_t i = 0; i + 1 < rows.size(); ++i) EXPECT_NE(rows[i].find(",inserted,gap_acceptance,"), std::string::npos) << rows[i];
  const nlohmann::json j = nlohmann::json::parse(read(out / "a" / "replay.json"));
  ASSERT_EQ(j.at("inserted").size(), 1u);
  ASSERT_EQ(j.at("inserted")[0].at("episodes").size(), 3u);
  for (const auto& e : j.at("inserted")[0].at("episodes")) EXPECT_FALSE(e.at("oncoming").empty()) << e.dump();
}

// The map's rules of every movement, as `ctp paths --map` lists them: MA is an all-way stop; EP0's
// junctions have an all-way stop and two approaches that yield to a priority road at a stop sign.
TEST(CliTrafficReplay, RecordedMapsListTheirRules) {
  const auto root = ctp::testing::interaction_data_dir();
  if (const std::string why = ctp::testing::missing_interaction_data({"maps/DR_USA_Intersection_MA.osm", "maps/DR_USA_Intersection_EP0.osm"});
      !why.empty()) {
    GTEST_SKIP() << why;
  }
  const auto out = fx::temp_dir("cli_traffic_replay_rules");
  Result r = run("paths --map " + (root / "maps" / "DR_USA_Intersection_MA.osm").string() + " --movement 'S>E' --no-png --out " + (out / "ma").string());
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* m : {"N>W", "W>S", "S>E", "E>N"}) {
    EXPECT_NE(r.output.find(std::string("movement ") + m + " rule: all_way_stop (regulatory element 50001"), std::string::npos) << m << "\n" << r.output;
  }
  EXPECT_NE(read(out / "ma" / "zone.json").find("\"all_way_stop\""), std::string::npos);
  r = run("paths --map " + (root / "maps" / "DR_USA_Intersection_EP0.osm").string() + " --movement 'ix1:E>N' --no-png --out " + (out / "ep0").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("rule: stop (regulatory element 5000"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("rule: all_way_stop (regulatory element 50001"), std::string::npos) << r.output;
}

// The guarantees of ctp sweep's writes (docs/evaluation.md, "What a kill, a full disk or a second
// run can do") on ctp replay: four rule-based episodes of the synthetic scene, a few seconds.

namespace fs = std::filesystem;

std::string replay_args(const fs::path& dir) {
  return "replay --map " + (dir / "four_way.osm").string() + " --tracks " + (dir / "vehicle_tracks_000.csv").string() +
         " --planners gap_acceptance,cautious --quiet --no-figures";
}

/// The data rows of DIR/episodes.csv as written (no header).
std::vector<std::string> data_rows(const fs::path& dir) {
  std::stringstream ss(read(dir / "episodes.csv"));
  std::vector<std::string> rows;
  std::string line;
  std::getline(ss, line);
  while (std::getline(ss, line)) rows.push_back(line);
  return rows;
}

/// `row` with its outcome changed (goal <-> timeout): another result for the same episode.
std::string with_other_outcome(const std::string& row) {
  std::vector<std::string> cells;  // every cell, the empty last ones too (getline would drop a trailing one)
  for (std::size_t pos = 0;;) {
    const std::size_t comma = row.find(',', pos);
    cells.push_back(row.substr(pos, comma - pos));
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  cells.at(13) = cells.at(13) == "goal" ? "timeout" : "goal";
  std::string out;
  for (const std::string& c : cells) out += (out.empty() ? "" : ",") + c;
  return out;
}

TEST(CliTrafficReplay, AResumeRepairsACutRowAndChecksEveryRow) {
  const fs::path dir = write_scene("cli_traffic_replay_resume");
  const std::string args = replay_args(dir) + " --out " + (dir / "out").string();
  ASSERT_EQ(run(args).status, 0);
  const std::string whole = read(dir / "out" / "episodes.csv");
  const std::string kept = whole.substr(0, whole.rfind('\n', whole.size() - 2) + 1);  // all rows but the last
  std::ofstream(dir / "out" / "episodes.csv", std::ios::trunc) << kept << "3,1,cautious,cau";
  Result r = run(args);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("ran 1 episodes (3 already done)"), std::string::npos) << r.output;
  EXPECT_EQ(read(dir / "out" / "episodes.csv").substr(0, kept.size()), kept) << "the finished rows, byte for byte";
  const std::vector<std::string> rows = data_rows(dir / "out");
  ASSERT_EQ(rows.size(), 4u);
  std::ofstream(dir / "out" / "episodes.csv", std::ios::app) << rows[2] << "\n";  // a duplicate counts once
  r = run(args);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("ran 0 episodes (4 already done)"), std::string::npos) << r.output;
  std::ofstream(dir / "out" / "episodes.csv", std::ios::app) << with_other_outcome(rows[2]) << "\n";
  r = run(args);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("episodes.csv:7: episode " + rows[2].substr(0, rows[2].find(',')) + " has another result here ("), std::string::npos)
      << r.output;
  std::ofstream(dir / "out" / "episodes.csv", std::ios::trunc) << kept << "9" << rows[0].substr(1) << "\n";
  r = run(args);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("episode 9 (gap_acceptance) is not from this replay (the replay has episodes 0 to 3)"), std::string::npos) << r.output;
  // Another replay (seed) in the folder: refused by replay.json before anything is touched.
  const std::string before = read(dir / "out" / "episodes.csv");
  for (const char* other : {" --seed 2", " --profile paper"}) {  // another seed; the planners under another profile
    r = run(args + other);
    EXPECT_EQ(r.status, 2) << other << ": " << r.output;
    EXPECT_NE(r.output.find("replay.json: the episodes in this directory come from a different replay"), std::string::npos) << r.output;
    EXPECT_EQ(read(dir / "out" / "episodes.csv"), before);
  }
}

TEST(CliTrafficReplay, AMergeRefusesContradictionsAndForeignRowsWritingNothing) {
  const fs::path dir = write_scene("cli_traffic_replay_merge");
  for (const char* s : {"0/2", "1/2"}) {
    ASSERT_EQ(run(replay_args(dir) + " --shard " + s + " --out " + (dir / ("s" + std::string(1, s[0]))).string()).status, 0);
  }
  fs::copy(dir / "s0", dir / "s0b");
  fs::remove(dir / "s0b" / ".ctp.lock");
  Result r = run("merge " + (dir / "s0").string() + " " + (dir / "s0b").string() + " " + (dir / "s1").string() + " --no-figures --out " +
                 (dir / "m").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("merged 4 of 4 replay episodes"), std::string::npos) << r.output;
  const std::string s0 = read(dir / "s0" / "episodes.csv");
  const std::string header = s0.substr(0, s0.find('\n') + 1);
  const std::vector<std::string> rows = data_rows(dir / "s0");
  std::ofstream(dir / "s0b" / "episodes.csv", std::ios::trunc) << header << with_other_outcome(rows[0]) << "\n";
  r = run("merge " + (dir / "s0").string() + " " + (dir / "s0b").string() + " --out " + (dir / "bad").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find((dir / "s0b" / "episodes.csv").string() + ":2: episode 0 has another result here ("), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("than on " + (dir / "s0" / "episodes.csv").string() + ":2"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "bad")) << "nothing written";
  std::ofstream(dir / "s0b" / "episodes.csv", std::ios::trunc) << header << "12" << rows[0].substr(1) << "\n";
  r = run("merge " + (dir / "s1").string() + " " + (dir / "s0b").string() + " --out " + (dir / "bad").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("episode 12 (gap_acceptance) is not from the replay of"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "bad")) << "nothing written";
}

TEST(CliTrafficReplay, ALockedFolderALinkAndAnOverwrittenInputAreRefused) {
  const fs::path dir = write_scene("cli_traffic_replay_refusals");
  fs::create_directories(dir / "busy");
  const int fd = ::open((dir / "busy" / ".ctp.lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);  // as a running ctp command holds it
  Result r = run(replay_args(dir) + " --out " + (dir / "busy").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--out " + (dir / "busy").string() + ": another ctp command is writing this folder"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "busy" / "episodes.csv"));
  r = run(replay_args(dir) + " --episode 0 --out " + (dir / "busy").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_FALSE(fs::exists(dir / "busy" / "steps.csv"));
  ::close(fd);  // the holder ends
  fs::create_directories(dir / "linked");
  fs::create_symlink(dir / "elsewhere.md", dir / "linked" / "summary.md");
  r = run(replay_args(dir) + " --out " + (dir / "linked").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find((dir / "linked" / "summary.md").string() + ": is a symbolic link"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "linked" / "episodes.csv")) << "refused before any work";
  fs::create_directories(dir / "own");
  fs::copy_file(dir / "vehicle_tracks_000.csv", dir / "own" / "episodes.csv");
  r = run("replay --map " + (dir / "four_way.osm").string() + " --tracks " + (dir / "own" / "episodes.csv").string() +
          " --planners cautious --quiet --no-figures --out " + (dir / "own").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("its episodes.csv would overwrite the input"), std::string::npos) << r.output;
}

// A write that fails (here: past the file-size limit, as a full disk fails) ends the command with
// status 1 and one line naming the file.
TEST(CliTrafficReplay, AFailedWriteEndsNonZeroNamingTheFile) {
  const fs::path dir = write_scene("cli_traffic_replay_full");
  const std::string cmd = "trap '' XFSZ; ulimit -f 4; " + std::string(CTP_BINARY) + " " + replay_args(dir) + " --out " + (dir / "out").string() + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string output;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), buf.size(), p) != nullptr) output += buf.data();
  const int st = pclose(p);
  ASSERT_TRUE(WIFEXITED(st)) << output;
  EXPECT_EQ(WEXITSTATUS(st), 1) << output;
  EXPECT_NE(output.find("ctp: failed: " + (dir / "out").string() + "/"), std::string::npos) << output;
  EXPECT_NE(output.find(": cannot write the file: File too large"), std::string::npos) << output;
  for (const auto& e : fs::directory_iterator(dir / "out")) {
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << "a temporary file left: " << e.path();
  }
}

}  // namespace
