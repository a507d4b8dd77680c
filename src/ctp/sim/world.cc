#include "ctp/sim/world.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "ctp/common/error.h"
#include "ctp/scene/kinematics.h"

namespace ctp::sim {


void OncomingSpec::check_relations(const std::string& where) const {
  if (change_at_s && change_to == intention) {
    throw FieldError(where + ".change_to", "expected an intention other than the vehicle's own");
  }
  if (move_off_s && !start_speed_mps) throw FieldError(where + ".move_off_s", "needs start_speed_mps (the speed it holds until it moves off)");
  if (speed_change_at_s.has_value() != speed_change_to_mps.has_value()) {
    throw FieldError(where + (speed_change_at_s ? ".speed_change_to_mps" : ".speed_change_at_s"),
                     "expected speed_change_at_s and speed_change_to_mps together (when, and the new cruise speed)");
  }
}

double World::cruise_now(const WorldVehicle& v) const {
  if (v.spec.move_off_s && t_s_ < *v.spec.move_off_s) return *v.spec.start_speed_mps;
  if (v.spec.speed_change_at_s && t_s_ >= *v.spec.speed_change_at_s) return *v.spec.speed_change_to_mps;
  return v.spec.speed_mps;
}

void World::record() {
  record_t_.push_back(t_s_);
  ego_record_.push_back({t_s_, ego_s_, ego_v_, ego_a_, path_});
  for (const WorldVehicle& v : vehicles_) {
    const geometry::Vec2 p = v.route.point_at(v.s_m);
    poses_.push_back({p.x, p.y, v.route.heading_at(v.s_m), v.present});
  }
}

void World::extend_vehicle_record(double until_s) {
  const double dt = params_.physics_step_s;
  while (t_s_ + 1e-9 < until_s) {
    step_vehicles(dt);
    t_s_ += dt;  // the ego no longer moves: its stop at the line is not counted on
    for (WorldVehicle& v : vehicles_) {
      if (!v.present && t_s_ + 1e-9 >= v.spec.appear_s) v.present = true;
    }
    record_t_.push_back(t_s_);
    for (const WorldVehicle& v : vehicles_) {
      const geometry::Vec2 p = v.route.point_at(v.s_m);
      poses_.push_back({p.x, p.y, v.route.heading_at(v.s_m), v.present});
    }
  }
}

void World::reserve_record(double decision_step_s, double after_s) {
  const double p = params_.physics_step_s;
  const double d = decision_step_s > 0.0 ? decision_step_s : p;
  const auto per_decision = static_cast<std::size_t>(std::max(1L, std::lround(d / p)));
  const auto decisions = static_cast<std::size_t>(std::ceil(params_.time_limit_s / d)) + 1;
  const auto after = static_cast<std::size_t>(std::ceil(std::max(0.0, after_s) / p)) + 1;
  const std::size_t steps = 1 + decisions * per_decision + after;  // the initial record, the episode's, the extension's
  record_t_.reserve(steps);
  ego_record_.reserve(steps);
  poses_.reserve(steps * vehicles_.size());
  trajectory_.reserve(static_cast<std::size_t>(std::ceil(params_.time_limit_s / kSample_s)) + 2);
}

World::World(const intersection::Intersection& x, scene::PathFamily paths, EgoStart ego, std::vector<OncomingSpec> others,
             WorldParams params, std::uint64_t seed, scene::EgoLimits limits)
    : x_(&x), scene_(x, paths, ego.size, limits), turn_(x.ego_paths()), family_(paths), ego_start_(ego), params_(params), rng_(seed),
      limits_(limits) {
  params_.validate();
  ego.validate();
  if (paths == scene::PathFamily::ctp) {
    paths_ = turn_.candidates;
    for (const auto& c : turn_.ctps) turn_s_.push_back(c.distance_m);
  } else {
    paths_ = {turn_.baseline};
    turn_s_ = {0.0};
    path_ = 0;
  }
  ego_s_ = -ego.distance_m;
  ego_v_ = ego.speed_mps;
  if (ego.stop_required) stop_ = scene::StopLine::owed(-0.5 * ego.size.length_m);  // the front on the line at s = 0
  int id = 0;
  for (OncomingSpec& o : others) {
    const std::string f = "oncoming[" + std::to_string(id) + "]";
    o.validate(f);
    if (o.approach == x.spec().ego_approach) throw InvalidInputError(f + ".approach: the ego's own approach");
    WorldVehicle v;
    v.id = id;
    v.spec = o;
    v.intention = o.intention;
    try {
      v.route = x.route_from(o.approach, o.lane, o.intention).path;
    } catch (const InvalidInputError& e) {
      throw InvalidInputError(f + ": " + e.what());
    }
    v.s_m = -o.distance_m;
    v.v_mps = o.start_speed_mps.value_or(o.speed_mps);
    v.cruise_mps = o.speed_mps;
    v.present = o.appear_s <= 0.0;
    vehicles_.push_back(std::move(v));
    ++id;
  }
  reserve_record(params_.physics_step_s, 0.0);
  measure();
  sample_ego();
  record();
}

void World::sample_ego() {
  const geometry::Path& p = path_ >= 0 ? paths_[static_cast<std::size_t>(path_)] : paths_.back();
  const geometry::Vec2 xy = p.point_at(ego_s_);
  trajectory_.push_back({t_s_, xy.x, xy.y, p.heading_at(ego_s_), ego_v_, ego_a_, ego_v_ * ego_v_ * p.curvature_at(ego_s_)});
}

double World::exit_s_m(int p) const {
  const geometry::Path& path = paths_[static_cast<std::size_t>(p)];
  const geometry::Vec2 h1 = geometry::unit(x_->ego_turn().exit.heading_rad);
  return path.length_m() - (turn_.goal - turn_.zone.E).dot(h1);
}

geometry::Vec2 World::ego_position() const {
  const geometry::Path& p = path_ >= 0 ? paths_[static_cast<std::size_t>(path_)] : paths_.back();
  return p.point_at(ego_s_);
}

double World::ego_heading_rad() const {
  const geometry::Path& p = path_ >= 0 ? paths_[static_cast<std::size_t>(path_)] : paths_.back();
  return p.heading_at(ego_s_);
}

geometry::Footprint World::ego_footprint() const {
  return {ego_position(), geometry::unit(ego_heading_rad()), ego_start_.size.length_m, ego_start_.size.width_m};
}

geometry::Footprint World::vehicle_footprint(const WorldVehicle& v) const {
  return {v.route.point_at(v.s_m), geometry::unit(v.route.heading_at(v.s_m)), v.spec.size.length_m, v.spec.size.width_m};
}

scene::Perception World::perceive() const {
  scene::Perception in;
  in.ego_s_m = ego_s_;
  in.ego_v_mps = ego_v_;
  in.ego_a_mps2 = ego_a_;
  in.ego_path = path_;
  in.stop_at_s_m = stop_.constraint();
  for (const WorldVehicle& v : vehicles_) {
    if (!v.present) continue;
    in.others.push_back({v.id, v.spec.approach, v.spec.lane, v.route.point_at(v.s_m), v.v_mps, v.spec.size, v.intention});
  }
  return in;
}

double World::behaviour_accel(WorldVehicle& v, double dt) {
  if (v.spec.change_at_s && !v.changed && t_s_ >= *v.spec.change_at_s && v.s_m < 0.0) {
    v.changed = true;
    v.intention = v.spec.change_to;
    v.route = x_->route_from(v.spec.approach, v.spec.lane, v.intention).path;  // all routes agree before s = 0
  }
  v.cruise_mps = cruise_now(v);
  if (v.spec.move_off_s && t_s_ < *v.spec.move_off_s) {
    // Creeping or standing: it holds its speed, whatever its behaviour, until it moves off.
    return std::clamp((v.cruise_mps - v.v_mps) / dt, -params_.comfort_decel_mps2, params_.comfort_accel_mps2);
  }
  double a = 0.0;
  switch (v.spec.behaviour) {
    case Behaviour::constant_speed:
      // Its cruise speed (only car following ever takes it off it).
      a = std::clamp((v.cruise_mps - v.v_mps) / dt, -params_.comfort_decel_mps2, params_.comfort_accel_mps2);
      break;
    case Behaviour::slow_to_turn: {
      double target = v.cruise_mps;
      if (v.intention != intersection::Intention::straight) {
        // The arc: the first segment with curvature.
        double arc_s = 0.0;
        double radius = 1e9;
        for (std::size_t k = 0; k < v.route.segments().size(); ++k) {
          if (!v.route.segments()[k].is_line()) {
            arc_s = v.route.segment_start_s(k);
            radius = v.route.segments()[k].radius_m();
            break;
          }
        }
        const double v_turn = std::min(v.cruise_mps, std::sqrt(params_.turn_lateral_accel_mps2 * radius));
        const double arc_end = arc_s + radius * std::numbers::pi / 2;
        if (v.s_m < arc_s) {
          const double d = arc_s - v.s_m;
          target = std::min(v.cruise_mps, std::sqrt(v_turn * v_turn + 2.0 * params_.comfort_decel_mps2 * d));
        } else if (v.s_m < arc_end) {
          target = v_turn;
        }
      }
      a = std::clamp((target - v.v_mps) / dt, -params_.comfort_decel_mps2, params_.comfort_accel_mps2);
      break;
    }
    case Behaviour::noisy: {
      const double sigma = v.spec.style == DrivingStyle::aggressive ? 1.0 : v.spec.style == DrivingStyle::neutral ? 0.5 : 0.25;
      // Ornstein-Uhlenbeck acceleration noise with a 2 s correlation time, pulled back to cruise speed.
      const double u1 = std::max(rng_.uniform(), 1e-300);
      const double u2 = rng_.uniform();
      const double g = std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
      v.noise_accel_mps2 += -v.noise_accel_mps2 * dt / 2.0 + sigma * std::sqrt(dt) * g;
      a = v.noise_accel_mps2 - 0.3 * (v.v_mps - v.cruise_mps);
      break;
    }
  }
  return a;
}

int path_to_commit(const std::vector<double>& turn_s_m, double ego_s_m, int committed_path, int paths) {
  if (committed_path >= 0) return committed_path;
  for (std::size_t i = 0; i < turn_s_m.size(); ++i) {
    if (turn_s_m[i] >= ego_s_m - 1e-9) return static_cast<int>(i);
  }
  return paths - 1;
}

double time_to_collision_s(geometry::Vec2 rel_m, geometry::Vec2 vrel_mps, double radius_m) {
  const double a = vrel_mps.squared_norm();
  const double b = 2.0 * rel_m.dot(vrel_mps);
  const double c = rel_m.squared_norm() - radius_m * radius_m;
  if (c <= 0.0) return 0.0;
  if (a > 1e-12 && b < 0.0) {
    const double disc = b * b - 4.0 * a * c;
    if (disc >= 0.0) return (-b - std::sqrt(disc)) / (2.0 * a);
  }
  return std::numeric_limits<double>::infinity();
}

double follow_safe_speed_mps(double room_m, double lead_v_mps, double brake_mps2) {
  return std::sqrt(std::max(0.0, 2.0 * brake_mps2 * room_m + lead_v_mps * lead_v_mps));
}

double follow_look_ahead_m(double v_mps, const WorldParams& p, double margin_m) {
  constexpr double kMinLookM = 10.0;
  return std::max(kMinLookM, v_mps * p.follow_reaction_s + v_mps * v_mps / (2.0 * p.follow_brake_mps2) + p.follow_min_gap_m + margin_m);
}

std::optional<double> World::following_accel(const WorldVehicle& v, double dt) const {
  // The nearest vehicle ahead in the same lane whose body is still on v's route: routes from one
  // lane coincide up to the stop line (s = 0) and diverge after it, so a leader on another route
  // counts until its rear is kDivergedM past the stop line (where a turn has taken it aside).
  // After that, while the two bodies are still near, v keeps the room to stop short of where,
  // both driving on at their speeds, its footprint would come within follow_min_gap_m of the
  // leader's (a left-turner cutting behind a slow straight-going leader, a right-turner swinging
  // close to one).
  const auto safe_speed = [&](double gap_m, double lead_v_mps) {
    const double room = gap_m - params_.follow_min_gap_m - v.v_mps * params_.follow_reaction_s;
    return follow_safe_speed_mps(room, lead_v_mps, params_.follow_brake_mps2);
  };
  const WorldVehicle* lead = nullptr;
  double v_safe = std::numeric_limits<double>::infinity();
  for (const WorldVehicle& l : vehicles_) {
    if (&l == &v || !l.present || l.spec.approach != v.spec.approach || l.spec.lane != v.spec.lane) continue;
    if (l.s_m <= v.s_m) continue;
    constexpr double kDivergedM = 3.0;
    const bool on_route = l.intention == v.intention || l.s_m - 0.5 * l.spec.size.length_m <= kDivergedM;
    if (on_route) {
      if (lead == nullptr || l.s_m < lead->s_m) lead = &l;
    } else if (const double free = free_distance_to(v, l); std::isfinite(free)) {
      // Where the two would meet: v must be able to stop short of it.
      v_safe = std::min(v_safe, safe_speed(free + params_.follow_min_gap_m, 0.0));
    }
  }
  if (lead != nullptr) {
    const double gap = lead->s_m - 0.5 * lead->spec.size.length_m - (v.s_m + 0.5 * v.spec.size.length_m);
    v_safe = std::min(v_safe, safe_speed(gap, lead->v_mps));
  }
  if (!std::isfinite(v_safe)) return std::nullopt;
  return std::max(-params_.follow_max_brake_mps2, (v_safe - v.v_mps) / dt);
}

double World::free_distance_to(const WorldVehicle& v, const WorldVehicle& other) const {
  // Both at their present speeds along their routes (v at least kMinSpeedMps, so that a stopped v
  // still looks ahead): the first advance of v, in steps of kStepM as far as v could need to stop
  // (at least kMinLookM), at which v's footprint would come within follow_min_gap_m of the
  // other's at the same instant; infinity if none.
  constexpr double kStepM = 0.25;
  constexpr double kMinSpeedMps = 1.0;
  const double look = follow_look_ahead_m(v.v_mps, params_);
  // Too far apart to matter within that advance: skip the scan.
  const double reach = look + other.v_mps * look / std::max(v.v_mps, kMinSpeedMps) +
                       0.5 * (v.spec.size.length_m + other.spec.size.length_m) + v.spec.size.width_m + other.spec.size.width_m;
  if ((other.route.point_at(other.s_m) - v.route.point_at(v.s_m)).norm() > reach) {
    return std::numeric_limits<double>::infinity();
  }
  const auto footprint = [](const WorldVehicle& w, double s) {
    return geometry::Footprint{w.route.point_at(s), geometry::unit(w.route.heading_at(s)), w.spec.size.length_m, w.spec.size.width_m};
  };
  const auto distance_after = [&](double d) {
    const double t = d / std::max(v.v_mps, kMinSpeedMps);
    return geometry::distance(footprint(v, v.s_m + d), footprint(other, other.s_m + other.v_mps * t));
  };
  // Already closer than the gap (side by side as the routes part): only coming closer counts.
  const double limit = std::min(params_.follow_min_gap_m, 0.9 * distance_after(0.0));
  // Per metre v advances, the bodies close by at most close_rate = 2 (1 + v_other / v): a point of
  // a footprint moves at most twice as fast as its centre on arcs of radius above its
  // half-diagonal (about 2.5 m), so the scan may skip ahead by what the present distance leaves.
  const double close_rate = 2.0 * (1.0 + other.v_mps / std::max(v.v_mps, kMinSpeedMps));
  double prev = 0.0;
  for (double d = kStepM; d <= look;) {
    const double dist = distance_after(d);
    if (dist < limit) {
      // The first kStepM sample past the last clear one that is not clear.
      for (double e = prev + kStepM; e < d; e += kStepM) {
        if (distance_after(e) < limit) return e - kStepM;
      }
      return d - kStepM;
    }
    prev = d;
    d += std::max(kStepM, (dist - limit) / close_rate);
  }
  return std::numeric_limits<double>::infinity();
}

void World::step_vehicles(double dt) {
  // Every acceleration from the same instant, then every vehicle moves.
  accel_.resize(vehicles_.size());
  for (std::size_t i = 0; i < vehicles_.size(); ++i) {
    WorldVehicle& v = vehicles_[i];
    if (!v.present) continue;
    double a = behaviour_accel(v, dt);
    if (params_.car_following) {
      if (const auto f = following_accel(v, dt)) a = std::min(a, *f);
    }
    accel_[i] = a;
  }
  for (std::size_t i = 0; i < vehicles_.size(); ++i) {
    WorldVehicle& v = vehicles_[i];
    if (!v.present) continue;
    const double a = accel_[i];
    const double v1 = std::max(0.0, v.v_mps + a * dt);
    v.s_m += scene::travel(v.v_mps, a, dt, std::numeric_limits<double>::infinity());
    v.v_mps = v1;
  }
}

void World::measure() {
  const geometry::Footprint e = ego_footprint();
  const geometry::Vec2 ve = geometry::unit(ego_heading_rad()) * ego_v_;
  for (const WorldVehicle& v : vehicles_) {
    if (!v.present) continue;
    const geometry::Footprint f = vehicle_footprint(v);
    const double d = geometry::distance(e, f);
    min_distance_m_ = std::min(min_distance_m_, d);
    if (geometry::overlaps(e, f)) outcome_ = Outcome::collision;
    const geometry::Vec2 vrel = geometry::unit(v.route.heading_at(v.s_m)) * v.v_mps - ve;
    min_ttc_s_ = std::min(min_ttc_s_, time_to_collision_s(f.centre - e.centre, vrel, 0.5 * (e.width_m + f.width_m)));
  }
}

void World::advance(double accel_mps2, bool turn, int committed_path, double duration_s, bool emergency) {
  if (outcome_ != Outcome::running) return;
  if (path_ < 0 && (turn || committed_path >= 0)) path_ = path_to_commit(turn_s_, ego_s_, committed_path, static_cast<int>(paths_.size()));
  const int n = std::max(1, static_cast<int>(std::lround(duration_s / params_.physics_step_s)));
  const double dt = duration_s / n;
  // The command within the speed envelope (an emergency stop is not held back by it); the
  // controller then moves the acceleration towards it at its jerk.
  scene_.set_stop_at(stop_.constraint());  // an owed stop: the controller cannot pass the line before it
  const double command = emergency ? -limits_.emergency_brake_mps2
                                   : scene_.effective_accel(path_, ego_s_, ego_v_, accel_mps2, duration_s, -params_.ego_max_brake_mps2, ego_a_);
  const double jerk = emergency ? limits_.emergency_jerk_mps3 : limits_.jerk_mps3;
  const double vmax = 20.0;
  for (int k = 0; k < n && outcome_ == Outcome::running; ++k) {
    const scene::LonMotion m = scene::ramp_motion({ego_v_, ego_a_}, command, jerk, dt, vmax);  // exact at a stop, as in the model
    ego_s_ += m.ds_m;
    ego_v_ = m.end.v_mps;
    ego_a_ = m.end.a_mps2;
    if (path_ < 0 && ego_s_ > turn_s_.back()) path_ = static_cast<int>(paths_.size()) - 1;
    step_vehicles(dt);
    t_s_ += dt;
    if (ego_start_.stop_required) stop_.update(t_s_, ego_s_, ego_v_, dt, params_.stop_speed_mps, params_.stop_zone_m);
    for (WorldVehicle& v : vehicles_) {
      if (!v.present && t_s_ + 1e-9 >= v.spec.appear_s) v.present = true;
    }
    if (path_ >= 0) {
      const geometry::Path& p = paths_[static_cast<std::size_t>(path_)];
      max_lat_ = std::max(max_lat_, ego_v_ * ego_v_ * std::abs(p.curvature_at(ego_s_)));
      if (!pass_time_s_ && ego_s_ >= exit_s_m(path_)) pass_time_s_ = t_s_;
    }
    measure();
    record();
    if (t_s_ + 1e-9 >= static_cast<double>(trajectory_.size()) * kSample_s) sample_ego();
    if (outcome_ == Outcome::running && path_ >= 0 && ego_s_ >= paths_[static_cast<std::size_t>(path_)].length_m()) {
      outcome_ = Outcome::goal;
    }
    if (outcome_ == Outcome::running && t_s_ >= params_.time_limit_s - 1e-9) outcome_ = Outcome::timeout;
  }
}

}  // namespace ctp::sim
