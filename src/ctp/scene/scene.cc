#include "ctp/scene/scene.h"

#include <algorithm>
#include <cmath>

#include "ctp/common/error.h"

namespace ctp::scene {

using geometry::Vec2;

namespace {

struct Run {
  intersection::SInterval s;
  double min_gap_m;
  double foot_s_m;
};

// Runs of s on `a` where a's footprint comes within `clearance_m` of b's lane (b's centreline
// widened by half of b's width).
std::vector<Run> footprint_runs(const geometry::Path& a, const VehicleSize& sa, const geometry::Path& b, const VehicleSize& sb,
                                double clearance_m, double spacing_m) {
  std::vector<Run> runs;
  const int n = std::max(1, static_cast<int>(std::ceil(a.length_m() / spacing_m)));
  // Every probe point lies within half the footprint's diagonal of its centre: a centre farther
  // than that (plus the clearance) from b's lane cannot be close, and needs one projection only.
  const double half_diagonal = sa.radius_m();
  bool open = false;
  for (int i = 0; i <= n; ++i) {
    const double s = std::min(a.length_m(), i * spacing_m);
    const Vec2 c = a.point_at(s);
    if (b.project_within(c).distance_m - 0.5 * sb.width_m - half_diagonal >= clearance_m) {
      open = false;
      continue;
    }
    const Vec2 t = geometry::unit(a.heading_at(s));
    const Vec2 l = t.left() * (0.5 * sa.width_m);
    const double h = 0.5 * sa.length_m;
    double gap = 1e18;
    double foot = 0.0;
    for (double u : {-1.0, -0.5, 0.0, 0.5, 1.0}) {
      for (double w : {-1.0, 0.0, 1.0}) {
        const geometry::Projection pr = b.project_within(c + t * (u * h) + l * w);
        const double g = pr.distance_m - 0.5 * sb.width_m;
        if (g < gap) {
          gap = g;
          foot = pr.s_m;
        }
      }
    }
    const bool close = gap < clearance_m;
    if (close && !open) runs.push_back({{s, s}, gap, foot});
    if (close) {
      runs.back().s.end_m = s;
      if (gap < runs.back().min_gap_m) {
        runs.back().min_gap_m = gap;
        runs.back().foot_s_m = foot;
      }
    }
    open = close;
  }
  return runs;
}

}  // namespace

std::vector<intersection::ConflictRegion> footprint_conflicts(const geometry::Path& a, const VehicleSize& size_a, const geometry::Path& b,
                                                    const VehicleSize& size_b, double clearance_m, double spacing_m) {
  const auto on_a = footprint_runs(a, size_a, b, size_b, clearance_m, spacing_m);
  const auto on_b = footprint_runs(b, size_b, a, size_a, clearance_m, spacing_m);
  std::vector<intersection::ConflictRegion> out;
  for (const Run& r : on_a) {
    const Run* best = nullptr;
    double best_gap = 1e18;
    for (const Run& o : on_b) {
      const double g = o.s.contains(r.foot_s_m) ? 0.0 : std::min(std::abs(o.s.begin_m - r.foot_s_m), std::abs(o.s.end_m - r.foot_s_m));
      if (g < best_gap) {
        best_gap = g;
        best = &o;
      }
    }
    if (best != nullptr) out.push_back({r.s, best->s, std::max(0.0, std::min(r.min_gap_m, best->min_gap_m))});
  }
  return out;
}

Scene::Scene(const intersection::Intersection& intersection, PathFamily family, VehicleSize ego_size, EgoLimits limits,
             double conflict_clearance_m)
    : intersection_(intersection), turn_(intersection.ego_paths()), family_(family), ego_size_(ego_size),
      ego_radius_m_(ego_size.radius_m()), limits_(limits),
      conflict_clearance_m_(conflict_clearance_m) {
  if (!(limits.lateral_accel_max_mps2 > 0.0 && limits.brake_mps2 > 0.0 && limits.max_speed_mps > 0.0)) {
    throw InvalidInputError("speed limits: expected positive lateral acceleration, braking and top speed");
  }
  approach_dir_ = geometry::unit(intersection_.ego_turn().start.heading_rad);
  const Vec2 h1 = geometry::unit(intersection_.ego_turn().exit.heading_rad);
  auto make = [&](std::string name, const geometry::Path& p, double turn_s) {
    EgoPath e;
    e.name = std::move(name);
    e.path = p;
    e.table = geometry::SampledPath(p, 0.25);
    e.turn_s_m = turn_s;
    e.goal_s_m = p.length_m();
    // The exit: where the path passes E along the target lane (its last segment is on that lane).
    const double to_goal = (turn_.goal - turn_.zone.E).dot(h1);
    e.exit_s_m = std::max(turn_s, p.length_m() - to_goal);
    return e;
  };
  if (family == PathFamily::ctp) {
    for (std::size_t i = 0; i < turn_.candidates.size(); ++i) {
      ego_.push_back(make(intersection::ctp_path_name(static_cast<int>(i)), turn_.candidates[i], turn_.ctps[i].distance_m));
    }
  } else {
    ego_.push_back(make("baseline", turn_.baseline, 0.0));
  }
  others_.reserve(kMaxOthers);
  // Speed envelopes: the curve speed, then a backward pass for the braking distance.
  for (const EgoPath& e : ego_) {
    const auto n = static_cast<std::size_t>(std::ceil((e.goal_s_m - kLimitFrom_m) / kLimitStep_m)) + 2;
    std::vector<double> v(n);
    for (std::size_t k = 0; k < n; ++k) {
      const double s = kLimitFrom_m + static_cast<double>(k) * kLimitStep_m;
      v[k] = comfortable_speed(e.table, s);
    }
    for (std::size_t k = n - 1; k-- > 0;) v[k] = std::min(v[k], std::sqrt(v[k + 1] * v[k + 1] + 2.0 * limits_.brake_mps2 * kLimitStep_m));
    limit_table_.emplace_back(v.begin(), v.end());
  }
  // Uncommitted: the envelope of the path the turn flag would commit to now (the next CTP ahead).
  // The ego can always still take that turn; past a CTP, the next path's envelope applies.
  const std::size_t na = limit_table_.back().size();
  approach_limit_.assign(na, static_cast<float>(limits_.max_speed_mps));
  for (std::size_t k = 0; k < na; ++k) {
    const double s = kLimitFrom_m + static_cast<double>(k) * kLimitStep_m;
    std::size_t p = ego_.size() - 1;
    for (std::size_t i = 0; i < ego_.size(); ++i) {
      if (ego_[i].turn_s_m >= s - 1e-9) {
        p = i;
        break;
      }
    }
    const auto& t = limit_table_[p];
    approach_limit_[k] = k < t.size() ? t[k] : t.back();
  }
}

double Scene::comfortable_speed(const geometry::SampledPath& p, double s_m) const {
  const EgoLimits& l = limits_;
  const double kappa = std::abs(p.curvature_at(s_m));
  // The curvature's rate along the path, over 1 m (the transitions step it in short arcs).
  const double rate = std::abs(std::abs(p.curvature_at(s_m + 0.5)) - std::abs(p.curvature_at(s_m - 0.5)));
  double v = l.max_speed_mps;
  if (kappa > 0.0) v = std::min(v, std::sqrt(l.lateral_accel_max_mps2 / kappa));
  if (kappa > 0.0 && l.yaw_rate_max_rps > 0.0) v = std::min(v, l.yaw_rate_max_rps / kappa);
  if (rate > 1e-9 && l.yaw_accel_max_rps2 > 0.0) v = std::min(v, std::sqrt(l.yaw_accel_max_rps2 / rate));
  if (rate > 1e-9 && l.lateral_jerk_max_mps3 > 0.0) v = std::min(v, std::cbrt(l.lateral_jerk_max_mps3 / rate));
  return v;
}

double Scene::speed_limit(int path, double s_m) const {
  const std::vector<float>& t = path < 0 ? approach_limit_ : limit_table_[static_cast<std::size_t>(path)];
  const double u = (s_m - kLimitFrom_m) / kLimitStep_m;
  double v = 0.0;
  if (u <= 0.0) {
    v = t.front();
  } else if (const auto k = static_cast<std::size_t>(u); k + 1 >= t.size()) {
    v = t.back();
  } else {
    const double f = u - static_cast<double>(k);
    v = t[k] + (t[k + 1] - t[k]) * f;
  }
  if (stop_at_s_m_ < kNoStop) v = std::min(v, std::sqrt(2.0 * limits_.brake_mps2 * std::max(0.0, stop_at_s_m_ - s_m)));
  return v;
}

double Scene::effective_accel(int path, double s_m, double v_mps, double accel_mps2, double dt_s,
                              double min_accel_mps2, double a_mps2) const {
  const double j = limits_.jerk_mps3;
  const double ramp_s = j > 0.0 && std::isfinite(j) ? std::max(0.0, a_mps2 + limits_.brake_mps2) / j : 0.0;
  const double ahead = s_m + v_mps * (dt_s + ramp_s);
  const double cap = (std::min(speed_limit(path, ahead), speed_limit(path, s_m + 0.5 * v_mps * dt_s)) - v_mps) / dt_s;
  return std::max(min_accel_mps2, std::min(accel_mps2, cap));
}

int Scene::add_vehicle(intersection::Arm approach, int lane, VehicleSize size) {
  if (num_others() >= kMaxOthers) {
    throw InvalidInputError("at most " + std::to_string(kMaxOthers) + " other vehicles are supported");
  }
  others_.push_back(lane_template(approach, lane, size));
  return num_others() - 1;
}

void Scene::replace_vehicle(int i, intersection::Arm approach, int lane, VehicleSize size) {
  if (i < 0 || i >= num_others()) throw InvalidInputError("no vehicle slot " + std::to_string(i) + " to replace");
  others_[static_cast<std::size_t>(i)] = lane_template(approach, lane, size);
}

const OtherVehicle& Scene::lane_template(intersection::Arm approach, int lane, const VehicleSize& size) {
  if (approach == intersection_.spec().ego_approach) {
    throw InvalidInputError("a vehicle on the ego's own approach (" + std::string(intersection::to_string(approach)) +
                            ") is not an oncoming vehicle");
  }
  // A vehicle on a lane whose geometry is known (precomputed, or of a vehicle seen before) with the
  // same footprint has the same routes and conflict regions: copy them instead of sampling the
  // footprints again (the costly part).
  if (const OtherVehicle* known = find_lane(approach, lane, size)) return *known;
  lanes_.push_back(lane_geometry(approach, lane, size));
  return lanes_.back();
}

const OtherVehicle* Scene::find_lane(intersection::Arm approach, int lane, const VehicleSize& size) const {
  for (const OtherVehicle& k : lanes_) {
    if (k.approach == approach && k.lane == lane && k.size.length_m == size.length_m && k.size.width_m == size.width_m) {
      return &k;
    }
  }
  return nullptr;
}

OtherVehicle Scene::lane_geometry(intersection::Arm approach, int lane, const VehicleSize& size) const {
  OtherVehicle v;
  v.approach = approach;
  v.lane = lane;
  v.size = size;
  v.radius_m = size.radius_m();
  v.conflicts.resize(ego_.size());
  bool any = false;
  for (int i = 0; i < kNumIntentions; ++i) {
    const auto it = intersection::kIntentions[static_cast<std::size_t>(i)];
    if (!intersection_.has_route(approach, it)) continue;
    const intersection::Route r = intersection_.route_from(approach, lane, it);
    v.possible[static_cast<std::size_t>(i)] = true;
    v.routes[static_cast<std::size_t>(i)] = r.path;
    v.tables[static_cast<std::size_t>(i)] = geometry::SampledPath(r.path, 0.25);
    for (std::size_t p = 0; p < ego_.size(); ++p) {
      auto& regions = v.conflicts[p][static_cast<std::size_t>(i)];
      regions = footprint_conflicts(ego_[p].path, ego_size_, r.path, size, conflict_clearance_m_, 0.1);
      // The paper's baseline waits at its stop line: the ego may not enter the intersection while a
      // route it crosses is threatened, so each region starts, on the ego's side, where the ego's
      // front is on the line (s is the footprint's centre).
      if (family_ == PathFamily::stop_line) {
        for (intersection::ConflictRegion& c : regions) c.ego_s.begin_m = std::min(c.ego_s.begin_m, -0.5 * ego_size_.length_m);
      }
    }
    any = true;
  }
  if (!any) throw InvalidInputError("the vehicle on the " + std::string(intersection::to_string(approach)) + " arm has no exit");
  for (int i = 0; i < kNumIntentions; ++i) v.prior[static_cast<std::size_t>(i)] = v.possible[static_cast<std::size_t>(i)] ? 1.0 : 0.0;
  return v;
}

int Scene::precompute_lanes(const VehicleSize& size) {
  int n = 0;
  for (intersection::Arm a : intersection::kArms) {
    if (a == intersection_.spec().ego_approach) continue;
    const intersection::SiteGeometry* site = intersection_.site();
    const int lanes = site != nullptr ? (site->arm_names[static_cast<int>(a)].empty() ? 0 : 1) : intersection_.spec().arm(a).lanes_in;
    bool routes = false;
    for (intersection::Intention it : intersection::kIntentions) routes = routes || intersection_.has_route(a, it);
    if (!routes) continue;
    for (int lane = 0; lane < lanes; ++lane) {
      if (find_lane(a, lane, size) != nullptr) continue;
      lanes_.push_back(lane_geometry(a, lane, size));
      ++n;
    }
  }
  return n;
}

void Scene::set_appearance(int i, int step, double s_m, double v_mps, std::array<double, kNumIntentions> prior) {
  OtherVehicle& v = others_.at(static_cast<std::size_t>(i));
  v.appear_step = step;
  v.appear_s_m = s_m;
  v.appear_v_mps = v_mps;
  for (int k = 0; k < kNumIntentions; ++k) {
    v.prior[static_cast<std::size_t>(k)] = v.possible[static_cast<std::size_t>(k)] ? prior[static_cast<std::size_t>(k)] : 0.0;
  }
}

Vec2 Scene::ego_point(int path, double s_m) const {
  // Uncommitted: on the approach line, which the last path follows up to its CTP.
  const EgoPath& p = path < 0 ? ego_.back() : ego_[static_cast<std::size_t>(path)];
  return p.table.point_at(s_m);
}

Vec2 Scene::ego_tangent(int path, double s_m) const {
  const EgoPath& p = path < 0 ? ego_.back() : ego_[static_cast<std::size_t>(path)];
  return p.table.tangent_at(s_m);
}

double Scene::ego_curvature(int path, double s_m) const {
  if (path < 0) return 0.0;
  return ego_[static_cast<std::size_t>(path)].table.curvature_at(s_m);
}

geometry::Footprint Scene::ego_footprint(int path, double s_m) const {
  return {ego_point(path, s_m), ego_tangent(path, s_m), ego_size_.length_m, ego_size_.width_m};
}

geometry::Footprint Scene::other_footprint(int vehicle, int intention, double s_m) const {
  const OtherVehicle& v = others_[static_cast<std::size_t>(vehicle)];
  const auto& t = v.tables[static_cast<std::size_t>(intention)];
  return {t.point_at(s_m), t.tangent_at(s_m), v.size.length_m, v.size.width_m};
}

Vec2 Scene::marching_xy(Vec2 world) const {
  const Vec2 fwd = approach_dir_;
  const Vec2 rel = world - turn_.zone.A;
  // -x is the side the ego turns to: its left for a left turn.
  const double turn_sign = turn_.zone.turn_angle_rad > 0.0 ? 1.0 : -1.0;
  return {-turn_sign * fwd.left().dot(rel), fwd.dot(rel)};
}

}  // namespace ctp::scene
