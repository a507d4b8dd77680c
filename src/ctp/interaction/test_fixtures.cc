#include "ctp/interaction/test_fixtures.h"

#include <fmt/format.h>

#include <numbers>
#include <utility>

namespace ctp::interaction::testing {

using geometry::Vec2;
using maps::testing::FourWaySpec;
using maps::testing::to_map;

namespace {

constexpr double kPi = std::numbers::pi;

Track make_track(const FourWaySpec& spec, std::int64_t id, const std::vector<std::pair<Vec2, double>>& local_states,
                 double speed_mps) {
  Track t;
  t.file = "synthetic";
  t.track_id = id;
  t.agent_type = "car";
  t.length_m = 4.5;
  t.width_m = 1.8;
  std::int64_t frame = 1;
  for (const auto& [p, h] : local_states) {
    TrackSample s;
    s.frame_id = frame;
    s.timestamp_ms = 100 * frame;
    ++frame;
    s.position = to_map(spec, p);
    const double psi = geometry::wrap_angle(h + spec.rotation_rad);
    s.velocity = geometry::unit(psi) * speed_mps;
    s.psi_rad = psi;
    t.samples.push_back(s);
  }
  return t;
}

}  // namespace

Track left_turn_track(const FourWaySpec& spec, const LeftTurnTrack& lt, std::int64_t track_id) {
  const double lane_c = spec.lane_width_m / 2.0;
  const double radius = lane_c - lt.onset_y_m;  // ends on y = lane_c heading west
  const double arc_len = radius * kPi / 2.0;
  const double len1 = lt.onset_y_m - lt.start_y_m;
  const double len3 = (lane_c - radius) - lt.end_x_m;
  std::vector<std::pair<Vec2, double>> states;
  const double ds = lt.speed_mps * kTrackDt_s;
  for (double s = 0.0; s <= len1 + arc_len + len3; s += ds) {
    if (s < len1) {
      states.push_back({{lane_c, lt.start_y_m + s}, kPi / 2});
    } else if (s < len1 + arc_len) {
      const double a = (s - len1) / radius;
      const Vec2 c{lane_c - radius, lt.onset_y_m};
      states.push_back({c + geometry::unit(a) * radius, kPi / 2 + a});
    } else {
      states.push_back({{lane_c - radius - (s - len1 - arc_len), lane_c}, kPi});
    }
  }
  return make_track(spec, track_id, states, lt.speed_mps);
}

Track straight_track(const FourWaySpec& spec, double speed_mps, std::int64_t track_id, int lane) {
  const double lane_c = spec.lane_width_m * (lane + 0.5);
  std::vector<std::pair<Vec2, double>> states;
  for (double y = -40.0; y <= 40.0; y += speed_mps * kTrackDt_s) states.push_back({{lane_c, y}, kPi / 2});
  return make_track(spec, track_id, states, speed_mps);
}

std::string tracks_csv(const std::vector<Track>& tracks, const std::string& eol) {
  std::string out = "track_id,frame_id,timestamp_ms,agent_type,x,y,vx,vy,psi_rad,length,width" + eol;
  for (const Track& t : tracks) {
    for (const TrackSample& s : t.samples) {
      out += fmt::format("{},{},{},{},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.2f},{:.2f}{}", t.track_id, s.frame_id,
                         s.timestamp_ms, t.agent_type, s.position.x, s.position.y, s.velocity.x, s.velocity.y, s.psi_rad,
                         t.length_m, t.width_m, eol);
    }
  }
  return out;
}

}  // namespace ctp::interaction::testing
