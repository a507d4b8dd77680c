// The replay on a synthetic four-way crossing (ctp/maps/test_fixtures.h) with tracks the tests
// write: episodes and unclassified tracks, a movement refused for its direction, a known at-fault
// and a known not-at-fault collision, reactive vehicles that brake for the ego and otherwise
// follow their log exactly, and the rows' CSV.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>

#include "ctp/common/error.h"
#include "ctp/interaction/test_fixtures.h"
#include "ctp/maps/test_fixtures.h"
#include "ctp/replay/replay_world.h"
#include "ctp/replay/run.h"

namespace ctp::replay {
namespace {

using geometry::Vec2;
constexpr double kPi = std::numbers::pi;
// Large enough for the default CTP ratios; without the map's all-way stop (the map's rules have
// their own tests below, on kStopSpec).
const maps::testing::FourWaySpec kSpec{.box_half_m = 10.0, .all_way_stop = false};
const maps::testing::FourWaySpec kStopSpec{.box_half_m = 10.0, .all_way_stop = true};

/// A track along a straight line at constant speed, in the fixtures' file ("synthetic").
interaction::Track line_track(std::int64_t id, Vec2 local_start, double heading_rad, double speed_mps, int frames, int first_frame,
                              const std::string& type = "car") {
  interaction::Track t;
  t.file = "synthetic";
  t.track_id = id;
  t.agent_type = type;
  t.length_m = 4.5;
  t.width_m = 1.8;
  for (int k = 0; k < frames; ++k) {
    interaction::TrackSample s;
    s.frame_id = first_frame + k;
    s.timestamp_ms = 100 * (first_frame + k);
    s.position = maps::testing::to_map(kSpec, local_start + geometry::unit(heading_rad) * (speed_mps * 0.1 * k));
    s.velocity = geometry::unit(heading_rad) * speed_mps;
    s.psi_rad = heading_rad;
    t.samples.push_back(s);
  }
  return t;
}

/// The recorded left turn (south approach to the west exit) the ego replaces, 31 m out at 4 m/s.
interaction::Track left_turner(std::int64_t id, double start_y_m = -40.0) {
  return interaction::testing::left_turn_track(kSpec, {.onset_y_m = -5.0, .speed_mps = 4.0, .start_y_m = start_y_m, .end_x_m = -40.0}, id);
}

Catalogue make(std::vector<interaction::Track> tracks, const std::string& movement = "all",
               const maps::testing::FourWaySpec& spec = kSpec) {
  return catalogue(maps::parse_lanelet_map(maps::testing::four_way_osm(spec), "four_way.osm"), std::move(tracks), movement, {});
}

std::size_t episode_of_track(const Catalogue& c, std::int64_t id) {
  for (const ReplayEpisode& e : c.episodes) {
    if (e.track && c.tracks[*e.track].track.track_id == id) return e.index;
  }
  ADD_FAILURE() << "no episode for track " << id;
  return 0;
}

class FixedAgent : public scene::Agent {
 public:
  FixedAgent(double accel_mps2, bool turn) : accel_(accel_mps2), turn_(turn) {}
  scene::Decision decide(const scene::Perception&) override {
    scene::Decision d;
    d.accel_mps2 = accel_;
    d.turn = turn_;
    return d;
  }
  std::string name() const override { return "fixed"; }

 private:
  double accel_;
  bool turn_;
};

ReplayMetrics drive(const Catalogue& c, std::size_t episode, AgentMode mode, scene::Agent& agent,
                    const std::function<void(const ReplayWorld&)>& each = {}) {
  ReplayParams p;
  p.world.time_limit_s = 20.0;
  ReplayWorld w(c, c.episodes.at(episode), mode, scene::PathFamily::ctp, {}, {}, p);
  while (w.outcome() == sim::Outcome::running) {
    const scene::Decision d = agent.decide(w.perceive());
    w.advance(d.accel_mps2, d.turn, d.path, 0.5);
    if (each) each(w);
  }
  return w.metrics();
}

TEST(Replay, RecordedVehicleArcLengthAndTimeAgree) {
  const RecordedVehicle r(left_turner(1));
  for (double t = r.t_begin_s(); t <= r.t_end_s(); t += 0.37) {
    const RecordedState s = r.at_time(t);
    EXPECT_NEAR(r.time_at_arc(s.s_m), t, 1e-6);
    EXPECT_NEAR((r.at_arc(s.s_m).position - s.position).norm(), 0.0, 1e-6);
  }
}

TEST(Replay, EveryTrackGetsAMovementOrAReason) {
  const Catalogue c = make({left_turner(1), interaction::testing::straight_track(kSpec, 6.0, 2),
                            line_track(3, {1.75, -30.0}, kPi / 2, 1.0, 50, 1, "pedestrian/bicycle")});
  ASSERT_EQ(c.episodes.size(), 1u);
  const ReplayEpisode& e = c.episodes[0];
  ASSERT_TRUE(e.track);
  EXPECT_EQ(c.tracks[*e.track].track.track_id, 1);
  EXPECT_EQ(e.kind, EpisodeKind::recorded_turn);
  EXPECT_NEAR(e.start_s_m, -20.0, 0.5);
  EXPECT_NEAR(e.start_speed_mps, 4.0, 1e-9);
  ASSERT_TRUE(e.human_time_to_pass_s);
  EXPECT_GT(*e.human_time_to_pass_s, 20.0 / 4.0);
  EXPECT_FALSE(c.tracks[1].movement.empty());  // the straight track has its movement
  ASSERT_EQ(c.unclassified.size(), 1u);
  EXPECT_EQ(c.tracks[c.unclassified[0].track].track.track_id, 3);
  EXPECT_NE(c.unclassified[0].reason.find("agent type"), std::string::npos);
}

TEST(Replay, AMovementWhoseEntryLaneIsDrivenTheOtherWayIsRefused) {
  // Three vehicles drive south on the ego's northbound entry lane, one left-turner north.
  std::vector<interaction::Track> wrong;
  for (int i = 0; i < 3; ++i) wrong.push_back(line_track(10 + i, {1.75, -10.0}, -kPi / 2, 6.0, 60, 1 + 100 * i));
  wrong.push_back(left_turner(1));
  const Catalogue all = make(wrong);
  std::string refused;
  for (const ReplayMovement& m : all.movements) {
    if (!m.refused.empty()) refused += m.name + ": " + m.refused + "\n";
  }
  EXPECT_NE(refused.find("N>W: recorded traffic drives its entry lane the other way (75 % of 4 tracks there)"), std::string::npos) << refused;
  EXPECT_EQ(std::count(refused.begin(), refused.end(), '\n'), 1) << refused;  // the other movements stand
  EXPECT_TRUE(all.episodes.empty());
  ASSERT_FALSE(all.unclassified.empty());
  EXPECT_NE(all.unclassified.back().reason.find("refused"), std::string::npos);
  EXPECT_THROW(make(wrong, "N>W"), InvalidInputError);
  EXPECT_NO_THROW(make({left_turner(1)}, "N>W"));
}

TEST(Replay, CollisionsAreClassifiedAsNuPlanDoes) {
  const Vec2 o{0.0, 0.0};
  EXPECT_EQ(classify_collision(o, 0.0, 0.01, false, {3.0, 0.0}, 0.0, 0.05), CollisionKind::ego_stopped);
  EXPECT_EQ(classify_collision(o, 0.0, 5.0, false, {-4.0, 0.5}, 0.1, 0.05), CollisionKind::hit_from_behind);
  EXPECT_EQ(classify_collision(o, 0.0, 5.0, true, {0.5, 2.0}, kPi / 2, 0.05), CollisionKind::entered_from_side);
  EXPECT_EQ(classify_collision(o, 0.0, 5.0, false, {0.5, 2.0}, kPi / 2, 0.05), CollisionKind::at_fault);
  EXPECT_EQ(classify_collision(o, 0.0, 5.0, true, {4.0, 0.3}, kPi, 0.05), CollisionKind::at_fault);
}

TEST(Replay, DrivingIntoCrossingTrafficIsAtFault) {
  FixedAgent go(1.5, true);
  // Where the ego, alone, crosses the southbound lane (local x = -1.75) and when.
  const Catalogue alone = make({left_turner(1)});
  double t_cross = -1.0, y_cross = 0.0;
  drive(alone, 0, AgentMode::log, go, [&](const ReplayWorld& w) {
    const Vec2 local = w.ego_position() - kSpec.centre;
    if (t_cross < 0.0 && local.x < -1.75) {
      t_cross = w.file_time_s();
      y_cross = local.y;
    }
  });
  ASSERT_GT(t_cross, 0.0);
  // A southbound vehicle at 8 m/s whose centre is there at that moment.
  const int frame = static_cast<int>(std::lround((t_cross - 6.0) * 10.0));
  const Catalogue c = make({left_turner(1), line_track(7, {-1.75, y_cross + 48.0}, -kPi / 2, 8.0, 121, frame)});
  const ReplayMetrics m = drive(c, episode_of_track(c, 1), AgentMode::log, go);
  EXPECT_EQ(m.outcome, sim::Outcome::collision);
  EXPECT_EQ(m.collision, CollisionKind::at_fault);
  EXPECT_EQ(drive(alone, 0, AgentMode::log, go).outcome, sim::Outcome::goal);
}

TEST(Replay, ARecordedFollowerRunsIntoAStoppingEgoNotByItsFaultAndAReactiveOneBrakes) {
  FixedAgent stop(-3.0, false);
  const Catalogue c = make({left_turner(1), left_turner(2, -50.0)});  // 2 follows 1, 10 m behind
  const std::size_t e = episode_of_track(c, 1);
  const ReplayMetrics logged = drive(c, e, AgentMode::log, stop);
  EXPECT_EQ(logged.outcome, sim::Outcome::collision);
  EXPECT_NE(logged.collision, CollisionKind::at_fault);
  EXPECT_NE(logged.collision, CollisionKind::none);
  double held_back_m = 0.0;
  bool exact_at_first = true;
  const ReplayMetrics reactive = drive(c, e, AgentMode::reactive, stop, [&](const ReplayWorld& w) {
    const ReplayVehicle& v = w.vehicles().at(0);
    const RecordedState log = v.rec->at_time(w.file_time_s());
    held_back_m = std::max(held_back_m, log.s_m - v.state.s_m);
    if (w.time_s() <= 0.5 + 1e-9) exact_at_first = exact_at_first && (log.position - v.state.position).norm() < 1e-9;
  });
  EXPECT_NE(reactive.outcome, sim::Outcome::collision);
  EXPECT_GT(held_back_m, 5.0);
  EXPECT_TRUE(exact_at_first);
}

TEST(Replay, AReactiveVehicleWithoutConflictReplaysItsLogExactly) {
  FixedAgent stop(-3.0, false);
  // Eastbound on the east exit road, going away from the junction: it never meets the ego.
  const Catalogue c = make({left_turner(1), line_track(4, {10.0, -1.75}, 0.0, 5.0, 80, 5)});
  double worst = 0.0;
  int seen = 0;
  drive(c, 0, AgentMode::reactive, stop, [&](const ReplayWorld& w) {
    for (const ReplayVehicle& v : w.vehicles()) {
      if (!v.present) continue;
      ++seen;
      worst = std::max(worst, (v.rec->at_time(w.file_time_s()).position - v.state.position).norm());
    }
  });
  EXPECT_GT(seen, 10);
  EXPECT_LT(worst, 1e-9);
}

TEST(Replay, RowsRoundTripThroughCsv) {
  ReplayRow r;
  r.episode = 7;
  r.replay_episode = 3;
  r.planner = "ours";
  r.kind = "pomdp";
  r.seed = 42;
  r.movement = "S>E";
  r.file = "vehicle_tracks_000.csv";
  r.track_id = 12;
  r.start_time_s = 12.3;
  r.agents = "reactive";
  r.start_speed_mps = 5.25;
  r.human_time_to_pass_s = 9.5;
  r.metrics.outcome = sim::Outcome::collision;
  r.metrics.collision = CollisionKind::hit_from_behind;
  r.metrics.min_distance_m = 0.0;
  r.metrics.progress = 0.5;
  r.comfortable = false;
  r.comfort_violation = "lon_jerk";
  r.decisions = 20;
  const std::string line = to_csv(r);
  const ReplayRow back = parse_replay_row(line, "episodes.csv", 2);
  EXPECT_EQ(to_csv(back), line);
  EXPECT_EQ(back.metrics.collision, CollisionKind::hit_from_behind);
  EXPECT_FALSE(back.metrics.time_to_pass_s);
  EXPECT_FALSE(back.metrics.stopped);
  EXPECT_FALSE(back.human_stopped);
  EXPECT_THROW(parse_replay_row("1,2,3", "episodes.csv", 5), InvalidInputError);
  // An inserted ego: no track, its kind in the row.
  ReplayRow inserted = r;
  inserted.episode_kind = EpisodeKind::inserted;
  inserted.track_id.reset();
  inserted.human_time_to_pass_s.reset();
  const ReplayRow ins = parse_replay_row(to_csv(inserted), "episodes.csv", 6);
  EXPECT_EQ(to_csv(ins), to_csv(inserted));
  EXPECT_EQ(ins.episode_kind, EpisodeKind::inserted);
  EXPECT_FALSE(ins.track_id);
  EXPECT_NE(to_csv(ins).find(",inserted,"), std::string::npos);
  // The stop columns: required and made by the ego, required and missed by the human.
  r.stop_rule = "all_way_stop";
  r.metrics.stopped = true;
  r.metrics.stop_s = 1.25;
  r.metrics.stop_offset_m = -0.5;
  r.human_stopped = false;
  const ReplayRow stops = parse_replay_row(to_csv(r), "episodes.csv", 3);
  EXPECT_EQ(to_csv(stops), to_csv(r));
  EXPECT_EQ(stops.stop_rule, "all_way_stop");
  EXPECT_EQ(stops.metrics.stopped, std::optional<bool>(true));
  EXPECT_EQ(stops.human_stopped, std::optional<bool>(false));
  std::string bad = to_csv(r);
  bad.replace(bad.find("all_way_stop"), 12, "stop_sign");
  EXPECT_THROW(parse_replay_row(bad, "episodes.csv", 4), InvalidInputError);
}

/// The left-turner, stopped for `wait_s` where its front reaches the all-way stop's line (then on as recorded).
interaction::Track stopping_left_turner(std::int64_t id, double wait_s) {
  interaction::Track t = left_turner(id);
  const double stop_y = -kStopSpec.box_half_m - kStopSpec.stop_line_back_m - 0.5 * t.length_m;
  std::size_t at = 0;
  for (std::size_t i = 0; i < t.samples.size(); ++i) {
    if (std::abs((t.samples[i].position - kStopSpec.centre).y - stop_y) < std::abs((t.samples[at].position - kStopSpec.centre).y - stop_y)) at = i;
  }
  const auto n = static_cast<std::size_t>(std::lround(wait_s * 10.0));
  interaction::TrackSample still = t.samples[at];
  still.velocity = {0.0, 0.0};
  t.samples.insert(t.samples.begin() + static_cast<std::ptrdiff_t>(at) + 1, n, still);
  for (std::size_t i = 0; i < t.samples.size(); ++i) {
    t.samples[i].frame_id = t.samples[0].frame_id + static_cast<int>(i);
    t.samples[i].timestamp_ms = 100 * static_cast<std::int64_t>(t.samples[i].frame_id);
  }
  return t;
}

// On the all-way stop every movement's rule requires the stop; the recorded driver who stopped at
// the line is scored as having stopped, the one who drove through as not.
TEST(Replay, TheMapsStopRuleScoresTheRecordedDriver) {
  const Catalogue c = make({left_turner(1), stopping_left_turner(2, 2.0)}, "all", kStopSpec);
  for (const ReplayMovement& m : c.movements) {
    EXPECT_EQ(m.rule.rule, maps::ApproachRule::all_way_stop) << m.name;
    EXPECT_NEAR(m.rule.stop_line_s_m, 0.0, 1e-6) << m.name;
  }
  const ReplayEpisode& through = c.episodes.at(episode_of_track(c, 1));
  const ReplayEpisode& stopped = c.episodes.at(episode_of_track(c, 2));
  EXPECT_EQ(through.human_stopped, std::optional<bool>(false));
  EXPECT_EQ(stopped.human_stopped, std::optional<bool>(true));
  EXPECT_NEAR(stopped.human_stop_s, 2.0, 0.11);
  ASSERT_TRUE(through.human_time_to_pass_s && stopped.human_time_to_pass_s);
  EXPECT_NEAR(*stopped.human_time_to_pass_s - *through.human_time_to_pass_s, 2.0, 0.11);
  // Without the map's rule nothing is required.
  const Catalogue free = make({left_turner(1)});
  EXPECT_EQ(free.movements[0].rule.rule, maps::ApproachRule::none);
  EXPECT_FALSE(free.episodes[0].human_stopped);
}

// An agent that never brakes is still held to the stop: the ego comes to rest with its front at
// the line before it passes it, and then drives on to its goal; without the rule it does not stop.
TEST(Replay, TheEgoMakesTheMapsStopBeforeItGoesOn) {
  FixedAgent go(2.0, true);
  const Catalogue c = make({left_turner(1)}, "all", kStopSpec);
  const double stop_at = -0.5 * scene::VehicleSize{}.length_m;
  const sim::WorldParams w;
  bool made = false, passed_early = false;
  double min_v = 1e9;
  const ReplayMetrics m = drive(c, 0, AgentMode::log, go, [&](const ReplayWorld& world) {
    made = made || (world.ego_v_mps() < w.stop_speed_mps && std::abs(world.ego_s_m() - stop_at) <= w.stop_zone_m);
    if (!made && world.ego_s_m() > stop_at + 0.4) passed_early = true;
    min_v = std::min(min_v, world.ego_v_mps());
  });
  EXPECT_EQ(m.outcome, sim::Outcome::goal);
  EXPECT_TRUE(made);
  EXPECT_FALSE(passed_early);
  EXPECT_EQ(m.stopped, std::optional<bool>(true));
  ASSERT_TRUE(m.stop_offset_m);
  EXPECT_LE(*m.stop_offset_m, 0.4);
  EXPECT_GE(*m.stop_offset_m, -w.stop_zone_m);
  EXPECT_GT(m.stop_s, 0.0);
  const ReplayMetrics free = drive(make({left_turner(1)}), 0, AgentMode::log, go);
  EXPECT_EQ(free.outcome, sim::Outcome::goal);
  EXPECT_FALSE(free.stopped);
  ASSERT_TRUE(m.time_to_pass_s && free.time_to_pass_s);
  EXPECT_GT(*m.time_to_pass_s, *free.time_to_pass_s);  // the stop costs time
  EXPECT_LT(min_v, w.stop_speed_mps);
}

}  // namespace
}  // namespace ctp::replay

namespace ctp::replay {
namespace {

// On a yield (or stop) approach the planner gives way to the priority road because it perceives
// the vehicles on it: a vehicle crossing on the priority road from the east is told to the planner
// of an ego turning left from the south (a minor road with a stop sign), from its own approach and
// before it reaches the junction, while the planner is told the stop it owes.
TEST(Replay, OnAStopApproachTheVehiclesOfThePriorityRoadArePerceived) {
  const maps::testing::FourWaySpec spec{.box_half_m = 10.0, .priority_east_west = true};
  interaction::Track west = line_track(5, {40.0, 1.75}, kPi, 6.0, 150, 1);
  const Catalogue c = make({left_turner(1), west}, "all", spec);
  const std::size_t e = episode_of_track(c, 1);
  EXPECT_EQ(c.movements[c.episodes[e].movement].rule.rule, maps::ApproachRule::stop);
  EXPECT_EQ(c.movements[c.episodes[e].movement].rule.priority_lanelets.size(), 2U);
  // Brakes to a stop short of the line (the stop stays owed all episode); counts the decisions
  // told of vehicle 5 on the east approach, east of the junction's box, with the stop owed.
  struct Told : FixedAgent {
    explicit Told(double east_x) : FixedAgent(-3.0, false), box_east_x(east_x) {}
    scene::Decision decide(const scene::Perception& p) override {
      steps += 1;
      for (const scene::PerceivedVehicle& v : p.others) {
        if (v.id == 5 && p.stop_at_s_m && v.approach == intersection::Arm::east && v.position.x > box_east_x) ++approaching;
      }
      return FixedAgent::decide(p);
    }
    double box_east_x;
    int steps = 0, approaching = 0;
  } told(spec.centre.x + spec.box_half_m);
  drive(c, e, AgentMode::log, told);
  ASSERT_GT(told.steps, 0);
  EXPECT_GT(told.approaching, 0) << "vehicle 5 was never told to the planner on its way to the junction, with the stop owed";
}

/// A vehicle of the east arm standing with its front on its all-way stop line from the first frame
/// for `wait_s`, then going straight on west at 5 m/s across the junction.
interaction::Track east_stopper(std::int64_t id, double wait_s) {
  interaction::Track t = line_track(id, {13.25, 0.5 * kStopSpec.lane_width_m}, kPi, 5.0, 120, 0);
  const interaction::TrackSample still{0, 0, t.samples[0].position, {0.0, 0.0}, kPi};
  t.samples.insert(t.samples.begin(), static_cast<std::size_t>(std::lround(wait_s * 10.0)), still);
  for (std::size_t i = 0; i < t.samples.size(); ++i) {
    t.samples[i].frame_id = static_cast<int>(i);
    t.samples[i].timestamp_ms = 100 * static_cast<std::int64_t>(i);
  }
  return t;
}

// The all-way stop's order in the world: the vehicle that reached its line first goes first. An
// agent that would go at once is held at its stop point (after its stop) until that vehicle has
// gone through the junction, then drives to its goal; the time held is reported.
TEST(Replay, OnAnAllWayStopTheEgoLetsTheVehicleThatArrivedFirstGoFirst) {
  FixedAgent go(2.0, true);
  constexpr double kWait_s = 8.0;
  const Catalogue c = make({left_turner(1), east_stopper(2, kWait_s)}, "all", kStopSpec);
  const std::size_t k = episode_of_track(c, 1);
  const double stop_at = -0.5 * scene::VehicleSize{}.length_m;
  bool early = false;
  const ReplayMetrics m = drive(c, k, AgentMode::log, go, [&](const ReplayWorld& w) {
    if (w.file_time_s() < kWait_s && w.ego_s_m() > stop_at + ReplayParams{}.all_way_stop.release_m + 0.3) early = true;
  });
  EXPECT_FALSE(early);
  EXPECT_EQ(m.outcome, sim::Outcome::goal);
  EXPECT_EQ(m.stopped, std::optional<bool>(true));
  EXPECT_GT(m.turn_wait_s, 1.0);
  EXPECT_GE(m.turns_given, 1);
  // Alone, the ego goes straight after its stop.
  const ReplayMetrics alone = drive(make({left_turner(1)}, "all", kStopSpec), 0, AgentMode::log, go);
  EXPECT_EQ(alone.outcome, sim::Outcome::goal);
  EXPECT_EQ(alone.turn_wait_s, 0.0);
  ASSERT_TRUE(m.time_to_pass_s && alone.time_to_pass_s);
  EXPECT_GT(*m.time_to_pass_s, *alone.time_to_pass_s + 1.0);
}

}  // namespace
}  // namespace ctp::replay

namespace ctp::replay {
namespace {

// Inserted episodes on the four-way crossing. The ego's movement is the left turn from the south
// approach (track 1's); its oncoming traffic comes from the north, crossing traffic from the east
// and west. Two southbound vehicles cross the junction at about 26 and 76 s, a westbound one at
// about 126 s; one northbound vehicle drives through from the ego's own approach at about 46 s
// (neither oncoming nor crossing); a parked car stands on the ego's start from 65 to 80 s; a car
// parked far down the east exit spans the file (0 to 150 s).
constexpr std::int64_t kParkedOnStart = 30;

interaction::Track parked_track(std::int64_t id, Vec2 map_position, double heading_rad, int first_frame, int frames) {
  interaction::Track t = line_track(id, {0.0, 0.0}, heading_rad, 0.0, frames, first_frame);
  for (interaction::TrackSample& s : t.samples) s.position = map_position;
  return t;
}

ReplayParams inserted_params(int per_movement) {
  ReplayParams p;
  p.inserted_per_movement = per_movement;
  p.inserted_spacing_s = 2.0;
  return p;
}

std::vector<interaction::Track> inserted_scene(bool parked_on_start) {
  std::vector<interaction::Track> t{left_turner(1), line_track(2, {40.0, -1.75}, 0.0, 0.0, 1501, 0)};
  for (int i = 0; i < 2; ++i) t.push_back(line_track(20 + i, {-1.75, 60.0}, -kPi / 2, 8.0, 150, 200 + 500 * i));
  t.push_back(line_track(22, {60.0, 1.75}, kPi, 8.0, 150, 1200));
  t.push_back(line_track(25, {1.75, -60.0}, kPi / 2, 8.0, 150, 400));
  if (parked_on_start) {
    const Catalogue probe = make({left_turner(1)}, "N>W");
    const ReplayMovement& m = probe.movements.at(0);
    const Vec2 h = geometry::unit(m.turn.spec.start.heading_rad);
    t.push_back(parked_track(kParkedOnStart, m.turn.spec.start.position - h * ReplayParams{}.start_distance_m, m.turn.spec.start.heading_rad, 650, 151));
  }
  return t;
}

Catalogue make_inserted(const std::vector<interaction::Track>& tracks, const ReplayParams& p) {
  return catalogue(maps::parse_lanelet_map(maps::testing::four_way_osm(kSpec), "four_way.osm"), tracks, "N>W", p);
}

std::vector<const ReplayEpisode*> inserted_of(const Catalogue& c) {
  std::vector<const ReplayEpisode*> out;
  for (const ReplayEpisode& e : c.episodes) {
    if (e.kind == EpisodeKind::inserted) out.push_back(&e);
  }
  return out;
}

/// Whether the recording has a vehicle from another approach than the ego's (not northbound) inside
/// the junction box at some time in [t, t + within]: found from the samples, not from the
/// catalogue's passages.
bool other_approach_in_box_within(const std::vector<interaction::Track>& tracks, double t_s, double within_s) {
  for (const interaction::Track& tr : tracks) {
    for (const interaction::TrackSample& s : tr.samples) {
      const double ts = 1e-3 * static_cast<double>(s.timestamp_ms);
      const Vec2 local = s.position - kSpec.centre;
      const bool in_box = std::abs(local.x) <= kSpec.box_half_m + 1.0 && std::abs(local.y) <= kSpec.box_half_m + 1.0;
      const bool northbound = s.velocity.y > 1.0 && std::abs(s.velocity.x) < 1.0;
      if (s.velocity.norm() > 1.0 && !northbound && in_box && ts >= t_s - 0.2 && ts <= t_s + within_s + 0.2) return true;
    }
  }
  return false;
}

TEST(ReplayInserted, EpisodesArePlacedOnlyWhereOncomingTrafficIs) {
  const std::vector<interaction::Track> tracks = inserted_scene(false);
  const ReplayParams p = inserted_params(1000);
  const Catalogue c = make_inserted(tracks, p);
  const std::vector<const ReplayEpisode*> ins = inserted_of(c);
  ASSERT_GE(ins.size(), 3u);
  EXPECT_EQ(ins.size(), c.inserted_candidates.at(0));
  std::array<int, 3> near_vehicle{};
  for (const ReplayEpisode* e : ins) {
    EXPECT_FALSE(e->track);
    EXPECT_FALSE(e->human_time_to_pass_s);
    EXPECT_FALSE(e->oncoming.empty());
    EXPECT_NEAR(e->start_s_m, -p.start_distance_m, 1e-9);
    EXPECT_NEAR(e->start_speed_mps, p.inserted_speed_mps, 1e-9);
    EXPECT_TRUE(other_approach_in_box_within(tracks, e->start_time_s, p.inserted_oncoming_within_s)) << e->start_time_s;
    for (int id : e->oncoming) EXPECT_TRUE(id >= 20 && id <= 22) << id;  // never the one from the ego's own approach
    for (int i = 0; i < 3; ++i) near_vehicle[static_cast<std::size_t>(i)] += std::abs(e->start_time_s - (24.0 + 50.0 * i)) < 8.0;
  }
  for (int n : near_vehicle) EXPECT_GT(n, 0);
  // After the recorded turn, which keeps index 0 and its seed.
  EXPECT_EQ(c.episodes.at(0).kind, EpisodeKind::recorded_turn);
  const Catalogue plain = make_inserted(tracks, {});
  EXPECT_TRUE(inserted_of(plain).empty());
  ASSERT_EQ(plain.episodes.size(), c.episodes.size() - ins.size());
  EXPECT_EQ(plain.episodes[0].track, c.episodes[0].track);
  EXPECT_EQ(plain.episodes[0].start_time_s, c.episodes[0].start_time_s);
}

TEST(ReplayInserted, NoStartOverlapsARecordedVehicleAndNoneIsRemoved) {
  const std::vector<interaction::Track> tracks = inserted_scene(true);
  const ReplayParams p = inserted_params(1000);
  const Catalogue c = make_inserted(tracks, p);
  // The second oncoming vehicle's moments are all taken by the car parked on the start.
  ASSERT_FALSE(c.insertion_skipped.empty());
  for (const InsertionSkip& k : c.insertion_skipped) {
    EXPECT_GE(k.time_s, 65.0 - 1e-9);
    EXPECT_LE(k.time_s, 80.0 + 1e-9);
    EXPECT_NE(k.reason.find("overlaps recorded track 30"), std::string::npos) << k.reason;
  }
  const std::vector<const ReplayEpisode*> ins = inserted_of(c);
  ASSERT_FALSE(ins.empty());
  for (const ReplayEpisode* e : ins) {
    EXPECT_FALSE(e->start_time_s >= 65.0 && e->start_time_s <= 80.0) << e->start_time_s;
    ReplayWorld w(c, *e, AgentMode::log, scene::PathFamily::ctp, {}, {}, p);
    EXPECT_EQ(w.outcome(), sim::Outcome::running);
    ASSERT_TRUE(w.metrics().min_distance_m);
    EXPECT_GE(*w.metrics().min_distance_m, p.inserted_clearance_m - 1e-9) << e->start_time_s;
    // Every recorded vehicle of the file that overlaps the episode's time is in its world.
    std::size_t expected = 0;
    for (const TrackInfo& t : c.tracks) expected += t.rec.t_end_s() >= e->start_time_s && t.rec.t_begin_s() <= e->start_time_s + p.world.time_limit_s;
    EXPECT_EQ(w.vehicles().size(), expected);
  }
}

TEST(ReplayInserted, TheSameFlagsGiveTheSameEpisodesSpreadOverTheCandidates) {
  const std::vector<interaction::Track> tracks = inserted_scene(true);
  const Catalogue all = make_inserted(tracks, inserted_params(1000));
  const Catalogue a = make_inserted(tracks, inserted_params(3));
  const Catalogue b = make_inserted(tracks, inserted_params(3));
  const std::vector<const ReplayEpisode*> ia = inserted_of(a), ib = inserted_of(b);
  ASSERT_EQ(ia.size(), 3u);
  ASSERT_EQ(ib.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(ia[i]->start_time_s, ib[i]->start_time_s);
    EXPECT_EQ(ia[i]->oncoming, ib[i]->oncoming);
    if (i > 0) {
      EXPECT_GE(ia[i]->start_time_s - ia[i - 1]->start_time_s, 2.0 - 1e-9);
    }
  }
  // Spread: the first and the last of the candidates' halves, not the first three.
  const std::vector<const ReplayEpisode*> every = inserted_of(all);
  EXPECT_GT(ia.back()->start_time_s, every[2]->start_time_s);
  ReplaySpec sa, sb;
  sa.catalogue = &a;
  sb.catalogue = &b;
  sa.params = sb.params = inserted_params(3);
  sa.planners = sb.planners = named_planners("gap_acceptance");
  EXPECT_EQ(replay_fingerprint(sa), replay_fingerprint(sb));
  EXPECT_NE(replay_fingerprint(sa).find("\"oncoming\""), std::string::npos);
  // Each kind's row identity: an inserted episode has no track, and its start time.
  const ReplayRow r = episode_identity(sa, ia[0]->index);
  EXPECT_EQ(r.episode_kind, EpisodeKind::inserted);
  EXPECT_FALSE(r.track_id);
  EXPECT_EQ(r.start_time_s, ia[0]->start_time_s);
}

}  // namespace
}  // namespace ctp::replay
