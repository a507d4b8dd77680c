#include "ctp/replay/replay_world.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "ctp/common/error.h"
#include "ctp/scene/kinematics.h"

namespace ctp::replay {

CollisionKind classify_collision(geometry::Vec2 ego_centre, double ego_heading_rad, double ego_speed_mps, bool ego_in_lane,
                                 geometry::Vec2 other_centre, double other_heading_rad, double stopped_speed_mps) {
  if (ego_speed_mps <= stopped_speed_mps) return CollisionKind::ego_stopped;
  const geometry::Vec2 h = geometry::unit(ego_heading_rad);
  const geometry::Vec2 rel = other_centre - ego_centre;
  const double lon = rel.dot(h);
  const double lat = rel.dot(h.left());
  constexpr double kSameWayRad = 1.05;  // 60 deg
  const bool same_way = std::abs(geometry::wrap_angle(other_heading_rad - ego_heading_rad)) < kSameWayRad;
  if (lon < 0.0 && -lon >= std::abs(lat) && same_way) return CollisionKind::hit_from_behind;
  if (ego_in_lane && std::abs(lat) > std::abs(lon)) return CollisionKind::entered_from_side;
  return CollisionKind::at_fault;
}

namespace {

/// How far a vehicle at arc length s on a path (pose(s) -> footprint) can move before its
/// footprint comes within `gap_m` of `other` (as it is now); infinity if not within `look_m`.
/// Already closer than the gap (side by side): only coming closer counts, as in sim::World.
template <typename FootprintAt>
double free_distance(FootprintAt footprint_at, double s_m, double look_m, const geometry::Footprint& other, double gap_m) {
  constexpr double kStepM = 0.5;
  const geometry::Footprint here = footprint_at(s_m);
  const double reach = look_m + here.bounding_radius_m() + other.bounding_radius_m() + gap_m;
  if ((here.centre - other.centre).norm() > reach) return std::numeric_limits<double>::infinity();
  const double limit = std::min(gap_m, 0.9 * geometry::distance(here, other));
  if (limit <= 0.0) return std::numeric_limits<double>::infinity();
  for (double d = kStepM; d <= look_m; d += kStepM) {
    if (geometry::distance(footprint_at(s_m + d), other) < limit) return d - kStepM;
  }
  return std::numeric_limits<double>::infinity();
}

/// The car-following rule of sim::World (sim::follow_safe_speed_mps) at `free_m` from the
/// obstacle; already within its reaction distance, a vehicle keeps to the obstacle's speed.
double safe_speed(double free_m, double v_mps, double lead_v_mps, const sim::WorldParams& w) {
  return sim::follow_safe_speed_mps(std::max(0.0, free_m - v_mps * w.follow_reaction_s), lead_v_mps, w.follow_brake_mps2);
}

/// sim::follow_look_ahead_m with a margin for the footprints' sampled scan.
double look_ahead_m(double v_mps, const sim::WorldParams& w) {
  constexpr double kLookMarginM = 2.0;
  return sim::follow_look_ahead_m(v_mps, w, kLookMarginM);
}

}  // namespace

ReplayWorld::ReplayWorld(const Catalogue& c, const ReplayEpisode& e, AgentMode mode, scene::PathFamily paths,
                         scene::VehicleSize ego_size, scene::EgoLimits limits, const ReplayParams& params)
    : c_(&c), m_(&c.movements.at(e.movement)), mode_(mode), params_(params), x_(m_->spec), scene_(x_, paths, ego_size, limits),
      turn_(x_.ego_paths()), ego_size_(ego_size), limits_(limits), t0_s_(e.start_time_s) {
  if (paths == scene::PathFamily::ctp) {
    paths_ = turn_.candidates;
    for (const auto& ctp : turn_.ctps) turn_s_.push_back(ctp.distance_m);
  } else {
    paths_ = {turn_.baseline};
    turn_s_ = {0.0};
    path_ = 0;
  }
  ego_s_ = ego_s0_ = e.start_s_m;
  ego_v_ = e.start_speed_mps;
  if (const auto at = stop_at_s_m(m_->rule, ego_size.length_m)) {
    stop_ = scene::StopLine::owed(*at);
    stop_owed_ = true;
    metrics_.stopped = false;
    if (m_->rule.rule == maps::ApproachRule::all_way_stop) order_.emplace(params_.all_way_stop);
  }
  const double t_end = t0_s_ + params_.world.time_limit_s;
  for (std::size_t k : c.tracks_of_file.at(e.file)) {
    const TrackInfo& t = c.tracks[k];
    // The replaced driver is removed (a recorded turn); an inserted ego removes no one.
    if (e.track == k || t.rec.t_end_s() < t0_s_ || t.rec.t_begin_s() > t_end) continue;
    ReplayVehicle v;
    v.id = static_cast<int>(t.track.track_id);
    v.rec = &t.rec;
    // Its passage through the ego's junction says its arm and where it went.
    for (const JunctionPassage& p : t.passages) {
      if (p.junction != m_->turn.junction || p.approach < 0 || static_cast<std::size_t>(p.approach) >= m_->arm_of_approach.size()) continue;
      v.arm = m_->arm_of_approach[static_cast<std::size_t>(p.approach)];
      if (p.kind == maps::TurnKind::kLeft) v.intention = intersection::Intention::left;
      if (p.kind == maps::TurnKind::kStraight) v.intention = intersection::Intention::straight;
      if (p.kind == maps::TurnKind::kRight) v.intention = intersection::Intention::right;
      v.exit_time_s = p.exit_time_s;
    }
    if (v.arm && (*v.arm == m_->site.ego_arm || !v.intention || !x_.has_route(*v.arm, *v.intention))) v.arm.reset();
    v.tau_s = t0_s_;
    v.present = t.rec.present_at(t0_s_);
    v.state = t.rec.at_time(t0_s_);
    vehicles_.push_back(v);
  }
  update_order(0.0);
  measure();
  sample_ego();
}

const geometry::Path& ReplayWorld::current_path() const {
  return path_ >= 0 ? paths_[static_cast<std::size_t>(path_)] : paths_.back();
}

geometry::Vec2 ReplayWorld::ego_position() const { return current_path().point_at(ego_s_); }
double ReplayWorld::ego_heading_rad() const { return current_path().heading_at(ego_s_); }

void ReplayWorld::sample_ego() {
  const geometry::Path& p = current_path();
  const geometry::Vec2 xy = p.point_at(ego_s_);
  const double heading = p.heading_at(ego_s_);
  trajectory_.push_back({t_s_, xy.x, xy.y, heading, ego_v_, ego_a_, ego_v_ * ego_v_ * p.curvature_at(ego_s_)});
  const geometry::Footprint f{xy, geometry::unit(heading), ego_size_.length_m, ego_size_.width_m};
  for (const geometry::Vec2& corner : f.corners()) {
    if (c_->map.find_lanelet(corner) < 0) {
      ++metrics_.offroad_samples;
      break;
    }
  }
}

scene::Perception ReplayWorld::perceive() {
  scene::Perception in;
  in.ego_s_m = ego_s_;
  in.ego_v_mps = ego_v_;
  in.ego_a_mps2 = ego_a_;
  in.ego_path = path_;
  in.stop_at_s_m = held_at();
  for (ReplayVehicle& v : vehicles_) {
    if (!v.present || !v.arm) continue;
    if (file_time_s() > v.exit_time_s + 1.0) continue;  // it has left the junction
    const geometry::Path& route = x_.route_from(*v.arm, 0, *v.intention).path;
    const double s_arm = (v.state.position - route.point_at(0.0)).dot(geometry::unit(route.heading_at(0.0)));
    if (!v.perceived && s_arm < -params_.perception_range_m) continue;
    if (!v.perceived) v.held = true;  // until the planner says otherwise (set_held)
    v.perceived = true;  // the planner keeps within its capacity the vehicles that matter (Planner)
    in.others.push_back({v.id, *v.arm, 0, v.state.position, v.state.speed_mps, {v.rec->length_m(), v.rec->width_m()}, v.intention});
  }
  return in;
}

void ReplayWorld::step_reactive(ReplayVehicle& v, double dt) {
  // Free: the log, exactly. Held back (tau behind the clock): the recorded path from where it is,
  // at the log's motion from there, regaining speed at reactive_accel_mps2; and never faster than
  // the car-following rule allows behind the ego, or behind a vehicle that was itself held back.
  const sim::WorldParams& w = params_.world;
  const RecordedVehicle& r = *v.rec;
  const double now = file_time_s();
  const bool lagging = v.tau_s < now - 1e-9;
  const double v0 = v.state.speed_mps;
  double s_next = r.at_time(v.tau_s + dt).s_m;
  if (lagging) s_next = std::min(s_next, v.state.s_m + v0 * dt + 0.5 * params_.reactive_accel_mps2 * dt * dt);
  const auto fp_at = [&](double s) { return r.footprint(r.at_arc(s)); };
  const double look = look_ahead_m(v0, w);
  double v_safe = std::numeric_limits<double>::infinity();
  const auto consider = [&](const geometry::Footprint& other, double other_heading_rad, double other_v_mps) {
    const double free = free_distance(fp_at, v.state.s_m, look, other, w.follow_min_gap_m);
    if (!std::isfinite(free)) return;
    const double along = std::max(0.0, other_v_mps * std::cos(other_heading_rad - v.state.heading_rad));
    v_safe = std::min(v_safe, safe_speed(free, v0, along, w));
  };
  consider({ego_position(), geometry::unit(ego_heading_rad()), ego_size_.length_m, ego_size_.width_m}, ego_heading_rad(), ego_v_);
  for (const ReplayVehicle& o : vehicles_) {
    if (&o == &v || !o.present || o.tau_s >= now - 1e-9) continue;
    consider(o.rec->footprint(o.state), o.state.heading_rad, o.state.speed_mps);
  }
  if (std::isfinite(v_safe)) {
    const double a = std::max(-w.follow_max_brake_mps2, (v_safe - v0) / dt);
    s_next = std::min(s_next, v.state.s_m + std::max(0.0, v0 * dt + 0.5 * a * dt * dt));
  }
  s_next = std::max(s_next, v.state.s_m);
  const double log_next = r.at_time(v.tau_s + dt).s_m;
  if (s_next >= log_next - 1e-9) {
    v.tau_s += dt;  // on its (possibly delayed) log
  } else {
    v.tau_s = std::min(v.tau_s + dt, std::max(v.tau_s, r.time_at_arc(s_next)));
  }
  const bool on_log = v.tau_s >= now + dt - 1e-9;
  if (on_log) {
    v.state = r.at_time(v.tau_s);
  } else {
    const double speed = (s_next - v.state.s_m) / dt;
    v.state = r.at_arc(s_next);
    v.state.speed_mps = speed;
  }
}

void ReplayWorld::step_vehicles(double dt) {
  const double now = file_time_s();
  for (ReplayVehicle& v : vehicles_) {
    const bool was = v.present;
    if (mode_ == AgentMode::log) {
      v.present = v.rec->present_at(now + dt);
      if (v.present) v.state = v.rec->at_time(now + dt);
      continue;
    }
    if (!was) {
      v.present = v.rec->present_at(now + dt);
      v.tau_s = now + dt;
      if (v.present) v.state = v.rec->at_time(v.tau_s);
      continue;
    }
    step_reactive(v, dt);
    v.present = v.tau_s <= v.rec->t_end_s() + 1e-9;
  }
}

void ReplayWorld::update_order(double dt) {
  if (!order_) return;
  constexpr double kOnRouteM = 3.0;  // a vehicle may be on a route of its arm within this of it
  order_in_.clear();
  for (const ReplayVehicle& v : vehicles_) {
    if (!v.present || !v.arm) continue;
    const scene::OtherVehicle& lane = scene_.lane_template(*v.arm, 0, {});
    const geometry::Path& any = lane.routes[static_cast<std::size_t>(*v.intention)];
    const double front_s = (v.state.position - any.point_at(0.0)).dot(geometry::unit(any.heading_at(0.0))) + 0.5 * v.rec->length_m();
    constexpr double kCrawlMps = 0.5;  // the speed a stopped vehicle's time to a region is counted at
    double crossing_in_s = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < static_cast<std::size_t>(scene::kNumIntentions); ++k) {
      if (!lane.possible[k]) continue;
      const geometry::FrenetPoint f = lane.routes[k].to_frenet(v.state.position);
      if (std::abs(f.d_m) > kOnRouteM) continue;
      for (std::size_t p = 0; p < lane.conflicts.size(); ++p) {
        if (path_ >= 0 && static_cast<int>(p) != path_) continue;
        for (const intersection::ConflictRegion& r : lane.conflicts[p][k]) {
          if (f.s_m >= r.other_s.end_m || ego_s_ >= r.ego_s.end_m) continue;
          crossing_in_s = std::min(crossing_in_s, std::max(0.0, r.other_s.begin_m - f.s_m) / std::max(v.state.speed_mps, kCrawlMps));
        }
      }
    }
    order_in_.push_back({v.id, front_s, v.state.speed_mps, crossing_in_s});
  }
  order_->update(t_s_, stop_.made, order_in_);
  if (held_at() && !stop_.pending) {
    metrics_.turn_wait_s += dt;
    if (order_->yield_to() != last_yield_to_) ++metrics_.turns_given;
  }
  last_yield_to_ = order_->yield_to();
}

std::optional<double> ReplayWorld::held_at() const {
  if (stop_.pending) return stop_.stop_at_s_m;
  if (order_ && stop_.made && order_->yield_to() && ego_s_ <= stop_.stop_at_s_m + params_.all_way_stop.release_m) return stop_.stop_at_s_m;
  return std::nullopt;
}

void ReplayWorld::set_held(const std::vector<int>& ids) {
  for (ReplayVehicle& v : vehicles_) v.held = v.perceived && (ids.empty() || std::find(ids.begin(), ids.end(), v.id) != ids.end());
}

std::optional<double> ReplayWorld::ego_follow_speed() const {
  const sim::WorldParams& w = params_.world;
  const geometry::Path& p = current_path();
  const auto fp_at = [&](double s) {
    return geometry::Footprint{p.point_at(s), geometry::unit(p.heading_at(s)), ego_size_.length_m, ego_size_.width_m};
  };
  const double look = look_ahead_m(ego_v_, w);
  std::optional<double> out;
  for (const ReplayVehicle& v : vehicles_) {
    if (!v.present || v.held) continue;
    const double free = free_distance(fp_at, ego_s_, look, v.rec->footprint(v.state), w.follow_min_gap_m);
    if (!std::isfinite(free)) continue;
    const double along = std::max(0.0, v.state.speed_mps * std::cos(v.state.heading_rad - ego_heading_rad()));
    const double vs = safe_speed(free, ego_v_, along, w);
    out = out ? std::min(*out, vs) : vs;
  }
  return out;
}

void ReplayWorld::measure() {
  const geometry::Vec2 ec = ego_position();
  const double eh = ego_heading_rad();
  const geometry::Footprint e{ec, geometry::unit(eh), ego_size_.length_m, ego_size_.width_m};
  const geometry::Vec2 ve = geometry::unit(eh) * ego_v_;
  for (const ReplayVehicle& v : vehicles_) {
    if (!v.present) continue;
    const geometry::Footprint f = v.rec->footprint(v.state);
    if ((f.centre - e.centre).norm() > 60.0) continue;
    min_distance_m_ = std::min(min_distance_m_, geometry::distance(e, f));
    if (metrics_.outcome == sim::Outcome::running && geometry::overlaps(e, f)) {
      metrics_.outcome = sim::Outcome::collision;
      metrics_.collision = classify_collision(ec, eh, ego_v_, ego_s_ < 0.0, f.centre, v.state.heading_rad, params_.stopped_speed_mps);
    }
    const geometry::Vec2 vrel = geometry::unit(v.state.heading_rad) * v.state.speed_mps - ve;
    min_ttc_s_ = std::min(min_ttc_s_, sim::time_to_collision_s(f.centre - e.centre, vrel, 0.5 * (e.width_m + f.width_m)));
  }
  if (min_distance_m_ < 1e8) metrics_.min_distance_m = min_distance_m_;
  if (min_ttc_s_ < 1e8) metrics_.min_ttc_s = min_ttc_s_;
  metrics_.too_close = min_distance_m_ < params_.world.safe_distance_m;
}

void ReplayWorld::advance(double accel_mps2, bool turn, int committed_path, double duration_s, bool emergency) {
  if (metrics_.outcome != sim::Outcome::running) return;
  if (path_ < 0 && (turn || committed_path >= 0)) path_ = sim::path_to_commit(turn_s_, ego_s_, committed_path, static_cast<int>(paths_.size()));
  const sim::WorldParams& w = params_.world;
  const int n = std::max(1, static_cast<int>(std::lround(duration_s / w.physics_step_s)));
  const double dt = duration_s / n;
  scene_.set_stop_at(held_at());  // an owed stop or another's turn: the controller cannot pass the line before it
  const double command = emergency ? -limits_.emergency_brake_mps2
                                   : scene_.effective_accel(path_, ego_s_, ego_v_, accel_mps2, duration_s, -w.ego_max_brake_mps2, ego_a_);
  for (int k = 0; k < n && metrics_.outcome == sim::Outcome::running; ++k) {
    double cmd = command;
    double jerk = emergency ? limits_.emergency_jerk_mps3 : limits_.jerk_mps3;
    if (const auto vs = ego_follow_speed(); vs && (*vs - ego_v_) / dt < cmd) {
      cmd = std::max(-w.follow_max_brake_mps2, (*vs - ego_v_) / dt);
      jerk = limits_.emergency_jerk_mps3;
    }
    const scene::LonMotion mo = scene::ramp_motion({ego_v_, ego_a_}, cmd, jerk, dt, 20.0);
    ego_s_ += mo.ds_m;
    ego_v_ = mo.end.v_mps;
    ego_a_ = mo.end.a_mps2;
    if (path_ < 0 && ego_s_ > turn_s_.back()) path_ = static_cast<int>(paths_.size()) - 1;
    step_vehicles(dt);
    t_s_ += dt;
    if (stop_owed_) stop_.update(t_s_, ego_s_, ego_v_, dt, w.stop_speed_mps, w.stop_zone_m);
    update_order(dt);
    if (path_ >= 0) {
      const geometry::Path& p = paths_[static_cast<std::size_t>(path_)];
      metrics_.max_lateral_accel_mps2 = std::max(metrics_.max_lateral_accel_mps2, ego_v_ * ego_v_ * std::abs(p.curvature_at(ego_s_)));
      const geometry::Vec2 h1 = geometry::unit(x_.ego_turn().exit.heading_rad);
      const double exit_s = p.length_m() - (turn_.goal - turn_.zone.E).dot(h1);
      if (!metrics_.time_to_pass_s && ego_s_ >= exit_s) metrics_.time_to_pass_s = t_s_;
    }
    measure();
    if (t_s_ + 1e-9 >= static_cast<double>(trajectory_.size()) * sim::World::kSample_s) sample_ego();
    if (metrics_.outcome == sim::Outcome::running && path_ >= 0 && ego_s_ >= current_path().length_m()) metrics_.outcome = sim::Outcome::goal;
    if (metrics_.outcome == sim::Outcome::running && t_s_ >= w.time_limit_s - 1e-9) metrics_.outcome = sim::Outcome::timeout;
  }
  const double total = current_path().length_m() - ego_s0_;
  metrics_.progress = std::clamp((ego_s_ - ego_s0_) / total, 0.0, 1.0);
  metrics_.duration_s = t_s_;
  if (stop_owed_) {
    metrics_.stopped = stop_.made;
    metrics_.stop_s = stop_.stopped_s;
    if (stop_.made) metrics_.stop_offset_m = stop_.offset_m;
  }
}

}  // namespace ctp::replay
