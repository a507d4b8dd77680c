#include "ctp/interaction/tracks.h"

#include <gtest/gtest.h>

#include <string>

#include "ctp/common/error.h"
#include "ctp/common/testing/error_message.h"
#include "ctp/interaction/test_fixtures.h"

namespace ctp::interaction {
namespace {

const std::string kHeader = "track_id,frame_id,timestamp_ms,agent_type,x,y,vx,vy,psi_rad,length,width\n";

std::string error_of(const std::string& text) {
  return ctp::testing::error_message([&] { parse_tracks(text, "t.csv"); });
}

TEST(Tracks, ParsesColumnsAndSplitsTracks) {
  const std::string csv = kHeader +
                          "1,1,100,car,1013.972,1028.383,-0.197,-4.541,-1.614,4.39,1.93\n"
                          "1,2,200,car,1013.954,1027.928,-0.191,-4.539,-1.613,4.39,1.93\n"
                          "7,5,500,car,-1.5,2e1,0,0,3.1,5.00,2.00\n";
  const auto tracks = parse_tracks(csv, "t.csv");
  ASSERT_EQ(tracks.size(), 2U);
  EXPECT_EQ(tracks[0].track_id, 1);
  ASSERT_EQ(tracks[0].samples.size(), 2U);
  EXPECT_DOUBLE_EQ(tracks[0].samples[1].position.x, 1013.954);
  EXPECT_DOUBLE_EQ(tracks[0].samples[1].position.y, 1027.928);
  EXPECT_DOUBLE_EQ(tracks[0].samples[1].velocity.y, -4.539);
  EXPECT_DOUBLE_EQ(tracks[0].samples[1].psi_rad, -1.613);
  EXPECT_EQ(tracks[0].samples[1].frame_id, 2);
  EXPECT_DOUBLE_EQ(tracks[0].length_m, 4.39);
  EXPECT_EQ(tracks[1].track_id, 7);
  EXPECT_EQ(tracks[1].samples[0].timestamp_ms, 500);
  EXPECT_DOUBLE_EQ(tracks[1].samples[0].position.y, 20.0);
  EXPECT_EQ(tracks[1].file, "t.csv");
}

TEST(Tracks, CrlfAndLfGiveTheSameTracks) {
  maps::testing::FourWaySpec spec;
  const std::vector<Track> in = {testing::left_turn_track(spec, {}, 3), testing::straight_track(spec, 5.0, 4)};
  const auto lf = parse_tracks(testing::tracks_csv(in, "\n"), "lf");
  const auto crlf = parse_tracks(testing::tracks_csv(in, "\r\n"), "crlf");
  ASSERT_EQ(lf.size(), 2U);
  ASSERT_EQ(crlf.size(), 2U);
  for (std::size_t i = 0; i < 2; ++i) {
    ASSERT_EQ(lf[i].samples.size(), in[i].samples.size());
    ASSERT_EQ(crlf[i].samples.size(), in[i].samples.size());
    for (std::size_t k = 0; k < lf[i].samples.size(); ++k) {
      EXPECT_EQ(lf[i].samples[k].position, crlf[i].samples[k].position);
      EXPECT_NEAR(lf[i].samples[k].position.x, in[i].samples[k].position.x, 5e-4);
    }
  }
}

TEST(Tracks, AcceptsAByteOrderMark) {
  const auto t = parse_tracks("\xEF\xBB\xBF" + kHeader + "1,1,100,car,1,2,0,0,0,4,2\n", "bom.csv");
  ASSERT_EQ(t.size(), 1U);
  EXPECT_EQ(t[0].samples.size(), 1U);
}

TEST(Tracks, MalformedInputNamesFileLineAndColumn) {
  EXPECT_NE(error_of("").find("empty file"), std::string::npos);
  EXPECT_NE(error_of("track_id,frame_id\n1,1\n").find("t.csv:1: expected the header"), std::string::npos);
  const std::string ok = "1,1,100,car,1,2,0,0,0,4,2\n";
  EXPECT_NE(error_of(kHeader + ok + "1,2,200,car,1,abc,0,0,0,4,2\n").find("t.csv:3: column 6 'y': expected a finite number, got 'abc'"),
            std::string::npos);
  EXPECT_NE(error_of(kHeader + "1,1,100,car,1,2,0,0,0,4\n").find("t.csv:2: 10 fields; expected 11 (missing column 11 'width')"),
            std::string::npos);
  EXPECT_NE(error_of(kHeader + "1,1,100,car,1,2,0,0,0,4,2,9\n").find("t.csv:2: more than 11 fields"), std::string::npos);
  EXPECT_NE(error_of(kHeader + "x,1,100,car,1,2,0,0,0,4,2\n").find("t.csv:2: column 1 'track_id': expected an integer"),
            std::string::npos);
  EXPECT_NE(error_of(kHeader + "1,1.5,100,car,1,2,0,0,0,4,2\n").find("column 2 'frame_id'"), std::string::npos);
  EXPECT_NE(error_of(kHeader + "1,1,100,car,1,nan,0,0,0,4,2\n").find("column 6 'y': expected a finite number"), std::string::npos);
  EXPECT_NE(error_of(kHeader + "1,1,100,car,1,2,0,0,0,-4,2\n").find("column 10 'length': expected a positive length"),
            std::string::npos);
  EXPECT_NE(error_of(kHeader + "1,1,100,car,1,2,0,0,9.5,4,2\n").find("column 9 'psi_rad'"), std::string::npos);
  EXPECT_NE(error_of(kHeader + "1,1,100,,1,2,0,0,0,4,2\n").find("column 4 'agent_type'"), std::string::npos);
  EXPECT_NE(error_of(kHeader + ok + "1,3,300,car,1,2,0,0,0,4,2\n").find("t.csv:3: column 2 'frame_id': expected frame 2"),
            std::string::npos);
  EXPECT_NE(error_of(kHeader + ok + "1,2,250,car,1,2,0,0,0,4,2\n").find("t.csv:3: column 3 'timestamp_ms': expected 200"),
            std::string::npos);
  EXPECT_NE(error_of(kHeader + ok + "2,1,100,car,1,2,0,0,0,4,2\n" + ok).find("t.csv:4: column 1 'track_id': track 1 appears again"),
            std::string::npos);
  EXPECT_NE(error_of(kHeader + ok + "\n" + ok).find("t.csv:3: empty line"), std::string::npos);
}

TEST(Tracks, FilesAndDirectories) {
  const auto dir = maps::testing::temp_dir("tracks");
  maps::testing::FourWaySpec spec;
  maps::testing::write_file(dir / "vehicle_tracks_001.csv",
                            testing::tracks_csv({testing::straight_track(spec, 5.0, 1)}));
  maps::testing::write_file(dir / "vehicle_tracks_000.csv", testing::tracks_csv({testing::straight_track(spec, 5.0, 1),
                                                                                 testing::straight_track(spec, 4.0, 2)}));
  maps::testing::write_file(dir / "notes.txt", "not a track file");
  const auto files = expand_track_paths({dir});
  ASSERT_EQ(files.size(), 2U);
  EXPECT_EQ(files[0].filename(), "vehicle_tracks_000.csv");
  const auto tracks = load_tracks({dir});
  ASSERT_EQ(tracks.size(), 3U);  // ids restart per file: (000, 1), (000, 2), (001, 1)
  EXPECT_EQ(tracks[2].track_id, 1);
  EXPECT_NE(tracks[0].file, tracks[2].file);
  EXPECT_THROW(expand_track_paths({dir / "missing.csv"}), InvalidInputError);
  // A device is named for what it is (it exists: "no such file" would mislead).
  try {
    (void)expand_track_paths({"/dev/zero"});
    ADD_FAILURE() << "expected an error";
  } catch (const InvalidInputError& e) {
    EXPECT_EQ(std::string(e.what()), "/dev/zero: is a character device, not a regular file; expected a track file or a directory of them");
  }
  const auto empty = maps::testing::temp_dir("tracks_empty");
  EXPECT_THROW(expand_track_paths({empty}), InvalidInputError);
  maps::testing::write_file(dir / "vehicle_tracks_002.csv", kHeader + "1,1,100,car,1,2,0,0,0,4\n");
  try {
    load_tracks({dir});
    FAIL() << "expected an error";
  } catch (const InvalidInputError& e) {
    EXPECT_NE(std::string(e.what()).find("vehicle_tracks_002.csv:2:"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
  std::filesystem::remove_all(empty);
}

}  // namespace
}  // namespace ctp::interaction
