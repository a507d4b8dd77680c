#include "ctp/sim/avoidability.h"

#include <gtest/gtest.h>

#include <cmath>

#include "ctp/scene/kinematics.h"

namespace ctp::sim {
namespace {

/// The default intersection with the paper's three CTP paths (line, arc, line), on which the
/// constructed cases below are laid out.
const intersection::Intersection& default_intersection() {
  static const intersection::Intersection x{[] {
    intersection::IntersectionSpec s;
    s.paths.transition_m = 0.0;
    s.paths.road_geometry_path = false;
    return s;
  }()};
  return x;
}

/// An arc length on the ego's first CTP path 2 m past where its footprint first meets the lane of
/// a straight-going oncoming vehicle: stopped there, the ego stands in that vehicle's way.
double stop_in_lane_s_m() {
  const auto& x = default_intersection();
  const geometry::Path ego = x.ego_paths().candidates[0];
  const geometry::Path route = x.route_from(intersection::Arm::north, 0, intersection::Intention::straight).path;
  const scene::VehicleSize size;
  for (double s = 0.0; s < ego.length_m(); s += 0.1) {
    const geometry::Footprint e{ego.point_at(s), geometry::unit(ego.heading_at(s)), size.length_m, size.width_m};
    for (double r = -20.0; r < 60.0; r += 0.25) {
      const geometry::Footprint f{route.point_at(r), geometry::unit(route.heading_at(r)), size.length_m, size.width_m};
      if (geometry::overlaps(e, f)) return s + 2.0;
    }
  }
  ADD_FAILURE() << "the ego's path never meets the oncoming lane";
  return 0.0;
}

/// The ego pulls off from its stop line, turns in and stops (emergency braking) in the lane of a
/// vehicle that drives straight through at 10 m/s: a collision. The vehicle is the one of `o`.
World stop_in_the_way(const OncomingSpec& o) {
  World w(default_intersection(), scene::PathFamily::ctp, {0.0, 0.0, {}}, {o}, WorldParams{}, 7, scene::EgoLimits{});
  const double target = stop_in_lane_s_m();
  while (w.outcome() == Outcome::running && w.time_s() < 20.0) {
    const double room = target - w.ego_s_m();
    const bool go = room > scene::stopping_distance({w.ego_v_mps(), w.ego_a_mps2()}, 8.0, 40.0) + 0.3;
    w.advance(go ? 2.0 : 0.0, true, 0, 0.1, !go);
  }
  return w;
}

OncomingSpec straight_through(double distance_m, double speed_mps = 10.0) {
  OncomingSpec o;
  o.distance_m = distance_m;
  o.speed_mps = speed_mps;
  return o;
}

TEST(Avoidability, AVehicleSeenFromTheStartWasAvoidableByNotStoppingInItsWay) {
  World w = stop_in_the_way(straight_through(60.0));
  ASSERT_EQ(w.outcome(), Outcome::collision);
  const double contact_s = w.time_s();
  const auto verdict = label_episode(w);
  ASSERT_TRUE(verdict.has_value());
  EXPECT_TRUE(verdict->avoidable);
  EXPECT_EQ(verdict->vehicle_id, 0);
  EXPECT_DOUBLE_EQ(verdict->visible_s, 0.0);
  EXPECT_NEAR(verdict->event_s, contact_s, 1e-9);
  EXPECT_GT(verdict->best_margin_m, 0.0);  // the motion found keeps clear of the vehicle throughout
  EXPECT_FALSE(verdict->motion.empty());
}

// The same ego motion and the same vehicle motion, but the vehicle appears 0.5 s before contact:
// the ego, standing in its lane, cannot get out of the way in time.
TEST(Avoidability, AVehicleAppearingHalfASecondBeforeContactAtSpeedWasNot) {
  const World probe = stop_in_the_way(straight_through(150.0, 20.0));
  ASSERT_EQ(probe.outcome(), Outcome::collision);
  const double appear = std::round((probe.time_s() - 0.5) / 0.05) * 0.05;
  OncomingSpec late = straight_through(150.0 - 20.0 * appear, 20.0);  // where it would have been then
  ASSERT_GT(late.distance_m, 0.0);
  late.appear_s = appear;
  World w = stop_in_the_way(late);
  ASSERT_EQ(w.outcome(), Outcome::collision);
  EXPECT_NEAR(w.time_s(), probe.time_s(), 0.051);
  const auto verdict = label_episode(w);
  ASSERT_TRUE(verdict.has_value());
  EXPECT_FALSE(verdict->avoidable);
  EXPECT_NEAR(verdict->visible_s, appear, 1e-6);
  EXPECT_NEAR(verdict->event_s - verdict->visible_s, 0.5, 0.11);
  EXPECT_GT(verdict->motions, 1000);  // the whole family was tried
}

TEST(Avoidability, AnEpisodeWithoutContactOrCloseCallHasNoVerdict) {
  World w(default_intersection(), scene::PathFamily::ctp, {20.0, 5.0, {}}, {straight_through(200.0)}, WorldParams{}, 1, scene::EgoLimits{});
  w.advance(0.0, false, -1, 2.0);
  EXPECT_FALSE(label_episode(w).has_value());
  EXPECT_FALSE(check_avoidability(w, 0.5).has_value());
}

// The check's verdict does not depend on how far past the event the record reaches beyond the
// horizon, and the vehicle record, extended, keeps moving the vehicle on at its speed.
TEST(Avoidability, TheExtendedRecordMovesTheVehiclesOnAlone) {
  World w = stop_in_the_way(straight_through(60.0));
  const std::size_t steps = w.record_times_s().size();
  ASSERT_EQ(steps, w.ego_record().size());
  w.extend_vehicle_record(w.time_s() + 1.0);
  ASSERT_GT(w.record_times_s().size(), steps + 15);
  const VehiclePose& a = w.recorded_pose(steps - 1, 0);
  const VehiclePose& b = w.recorded_pose(w.record_times_s().size() - 1, 0);
  const double dt = w.record_times_s().back() - w.record_times_s()[steps - 1];
  EXPECT_NEAR(std::hypot(b.x_m - a.x_m, b.y_m - a.y_m), 10.0 * dt, 1e-6);
}

}  // namespace
}  // namespace ctp::sim
