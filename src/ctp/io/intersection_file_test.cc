#include "ctp/io/intersection_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "ctp/common/error.h"
#include "ctp/common/testing/error_message.h"

namespace ctp::io {
namespace {

std::string shipped(const std::string& name) { return std::string(CTP_SOURCE_DIR) + "/data/intersections/" + name; }

std::string error_of(const std::string& text) {
  return ctp::testing::error_message([&] { return parse_intersection(YamlValue::load_string(text, "t.yaml")); });
}

TEST(IntersectionFile, ShippedFilesLoadAndBuildPaths) {
  for (const char* name : {"default.yaml", "asymmetric.yaml", "left_hand.yaml"}) {
    const intersection::Intersection x{load_intersection_file(shipped(name))};
    const intersection::TurnPaths tp = x.ego_paths();
    EXPECT_EQ(tp.candidates.size(), x.spec().paths.candidate_ratios().size()) << name;
    EXPECT_FALSE(x.routes().empty());
  }
  const intersection::Intersection d{load_intersection_file(shipped("default.yaml"))};
  EXPECT_NEAR(d.ego_paths().zone.L_m, 12.75, 1e-12);
  const intersection::Intersection l{load_intersection_file(shipped("left_hand.yaml"))};
  EXPECT_EQ(l.spec().traffic, intersection::TrafficSide::left);
  EXPECT_LT(l.ego_paths().zone.turn_angle_rad, 0.0);
}

TEST(IntersectionFile, EmptyDocumentIsTheDefault) {
  const intersection::IntersectionSpec s = parse_intersection(YamlValue::load_string("{}", "e.yaml"));
  EXPECT_EQ(s.arm(intersection::Arm::north).lanes_in, 2);
  EXPECT_EQ(s.paths.ratios.size(), 3U);
}

TEST(IntersectionFile, AllSetsEveryArmAndArmsOverride) {
  const auto s = parse_intersection(
      YamlValue::load_string("arms:\n  all: {lanes_in: 1, lanes_out: 1, lane_width_m: 3.25}\n  north: {lanes_in: 3}\n", "a.yaml"));
  EXPECT_EQ(s.arm(intersection::Arm::south).lanes_in, 1);
  EXPECT_DOUBLE_EQ(s.arm(intersection::Arm::east).lane_width_m, 3.25);
  EXPECT_EQ(s.arm(intersection::Arm::north).lanes_in, 3);
  EXPECT_EQ(s.arm(intersection::Arm::north).lanes_out, 1);
}

TEST(IntersectionFile, RoundTripThroughYaml) {
  const intersection::Intersection a{load_intersection_file(shipped("asymmetric.yaml"))};
  const intersection::Intersection b{parse_intersection(YamlValue::load_string(to_yaml(a), "rt.yaml"))};
  for (intersection::Arm arm : intersection::kArms) EXPECT_DOUBLE_EQ(a.stop_line_m(arm), b.stop_line_m(arm));
  EXPECT_DOUBLE_EQ(a.ego_paths().zone.L_m, b.ego_paths().zone.L_m);
}

TEST(IntersectionFile, BadInputGetsAClearError) {
  EXPECT_NE(error_of("arms:\n  north: {lane_width: 3}\n").find("t.yaml:2:11: arms.north.lane_width: unknown field"),
            std::string::npos)
      << error_of("arms:\n  north: {lane_width: 3}\n");
  EXPECT_NE(error_of("nmae: x\n").find("did you mean 'name'"), std::string::npos);
  EXPECT_NE(error_of("traffic: middle\n").find("traffic: 'middle'"), std::string::npos);
  EXPECT_NE(error_of("arms:\n  east: {lane_width_m: -3}\n").find("t.yaml:2:24: arms.east.lane_width_m = -3: expected 2 to 6 m"),
            std::string::npos)
      << error_of("arms:\n  east: {lane_width_m: -3}\n");
  EXPECT_NE(error_of("paths: {ratios: [0.2, 1.2]}\n").find("paths.ratios[1] = 1.2: expected in [0, 1)"),
            std::string::npos);
  EXPECT_NE(error_of("paths: {ratios: [0.6, 0.4]}\n").find("strictly increasing"), std::string::npos);
  EXPECT_NE(error_of("ego: {approach: up}\n").find("ego.approach: 'up'; expected north, east, south or west"), std::string::npos);
  EXPECT_NE(error_of("arms:\n  south: {stop_line_m: 3}\n").find("arms.south.stop_line_m = 3: expected at least 7 m"),
            std::string::npos);
}

TEST(PathParamsFile, ReadsThePathsSectionOverTheBaseAndValidates) {
  const auto dir = std::filesystem::temp_directory_path() / ("ctp_path_params_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  };
  intersection::PathParams base;
  base.conflict_distance_m = 2.0;
  const intersection::PathParams p =
      load_path_params_file(write("ok.yaml", "# learnt\npaths:\n  ratios: [0.3, 0.5]\n  min_turn_radius_m: 3\n"), base);
  EXPECT_EQ(p.ratios, (std::vector<double>{0.3, 0.5}));
  EXPECT_EQ(p.min_turn_radius_m, 3.0);
  EXPECT_EQ(p.goal_beyond_exit_m, base.goal_beyond_exit_m);
  EXPECT_EQ(p.conflict_distance_m, 2.0);  // not in the file: the base's
  auto error_of_file = [&](const std::string& name, const std::string& text) {
    return ctp::testing::error_message([&] { return load_path_params_file(write(name, text)); });
  };
  EXPECT_NE(error_of_file("k.yaml", "paths:\n  ratio: [0.2]\n").find("k.yaml:2"), std::string::npos);
  EXPECT_NE(error_of_file("top.yaml", "name: x\npaths: {}\n").find("name: unknown field"), std::string::npos);
  const std::string bad = error_of_file("r.yaml", "paths:\n  ratios: [0.6, 0.2]\n");
  EXPECT_NE(bad.find("r.yaml:2:17: paths.ratios[1] = 0.2"), std::string::npos) << bad;
  std::filesystem::remove_all(dir);
}

TEST(RatioList, ParsesAndRejects) {
  EXPECT_EQ(parse_ratio_list("0.2,0.4,0.6", "--ratios"), (std::vector<double>{0.2, 0.4, 0.6}));
  EXPECT_THROW((void)parse_ratio_list("0.2,x", "--ratios"), InvalidInputError);
  EXPECT_THROW((void)parse_ratio_list("", "--ratios"), InvalidInputError);
  EXPECT_THROW((void)parse_ratio_list("0.2,,0.4", "--ratios"), InvalidInputError);
}

}  // namespace
}  // namespace ctp::io
