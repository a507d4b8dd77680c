#include "ctp/sim/avoidability.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "ctp/intersection/turn.h"
#include "ctp/scene/kinematics.h"

namespace ctp::sim {

namespace {

constexpr double kVmaxMps = 20.0;  // the world's own cap on the ego's speed

/// A two-phase command on one path: a1 for tau_s from the start, then a2.
struct Motion {
  int path = 0;
  double a1_mps2 = 0.0;
  double tau_s = 0.0;
  double a2_mps2 = 0.0;
};

/// What the search needs of the world, looked up once.
class Search {
 public:
  Search(const World& w, double clearance_m, const AvoidabilityParams& p) : w_(w), clearance_m_(clearance_m), params_(p) {}

  geometry::Footprint ego_footprint(int path, double s_m) const {
    const geometry::Path& p = w_.ego_paths()[static_cast<std::size_t>(path)];
    return {p.point_at(s_m), geometry::unit(p.heading_at(s_m)), w_.ego_size().length_m, w_.ego_size().width_m};
  }
  geometry::Footprint vehicle_footprint(std::size_t step, std::size_t i) const {
    const VehiclePose& q = w_.recorded_pose(step, i);
    const scene::VehicleSize& size = w_.vehicles()[i].spec.size;
    return {{q.x_m, q.y_m}, geometry::unit(q.heading_rad), size.length_m, size.width_m};
  }
  /// Below the threshold: overlapping for a collision, closer than the clearance otherwise.
  bool below(double distance_m) const { return clearance_m_ <= 0.0 ? distance_m <= 0.0 : distance_m < clearance_m_; }

  /// The first recorded step of the episode at which the ego came below the threshold, and the vehicle.
  std::optional<std::pair<std::size_t, std::size_t>> first_event() const {
    const auto& ego = w_.ego_record();
    const int last_path = static_cast<int>(w_.ego_paths().size()) - 1;
    for (std::size_t k = 0; k < ego.size(); ++k) {
      const geometry::Footprint e = ego_footprint(ego[k].path >= 0 ? ego[k].path : last_path, ego[k].s_m);
      for (std::size_t i = 0; i < w_.vehicles().size(); ++i) {
        if (w_.recorded_pose(k, i).present && below(geometry::distance(e, vehicle_footprint(k, i)))) return std::pair{k, i};
      }
    }
    return std::nullopt;
  }

  /// The smallest clearance the motion keeps from step k0 to the end of the record (or until the
  /// ego leaves its path), stopping as soon as it is no more than `bound`; -infinity when the
  /// motion would need more lateral grip than the road has.
  double clearance_of(const Motion& m, std::size_t k0, double bound) const {
    const EgoRecord& start = w_.ego_record()[k0];
    const geometry::Path& path = w_.ego_paths()[static_cast<std::size_t>(m.path)];
    const scene::EgoLimits& lim = w_.limits();
    const auto& t = w_.record_times_s();
    double s = start.s_m;
    scene::LonState st{start.v_mps, start.a_mps2};
    double worst = std::numeric_limits<double>::infinity();
    const double reach = w_.ego_size().radius_m();
    for (std::size_t k = k0; k < t.size(); ++k) {
      if (k > k0) {
        const double cmd = t[k - 1] - t[k0] < m.tau_s - 1e-9 ? m.a1_mps2 : m.a2_mps2;
        const double jerk = cmd <= -params_.brake_mps2 + 1e-9 ? params_.brake_jerk_mps3 : lim.jerk_mps3;
        const scene::LonMotion step = scene::ramp_motion(st, cmd, jerk, t[k] - t[k - 1], kVmaxMps);
        s += step.ds_m;
        st = step.end;
      }
      if (s >= path.length_m()) return worst;  // it has left: the episode's goal
      if (st.v_mps * st.v_mps * std::abs(path.curvature_at(s)) > params_.grip_mps2) return -std::numeric_limits<double>::infinity();
      const geometry::Footprint e = ego_footprint(m.path, s);
      for (std::size_t i = 0; i < w_.vehicles().size(); ++i) {
        if (!w_.recorded_pose(k, i).present) continue;
        const geometry::Footprint f = vehicle_footprint(k, i);
        // Far apart (beyond both bounding circles and the running minimum): no need for the exact distance.
        if ((f.centre - e.centre).norm() - reach - f.bounding_radius_m() >= worst) continue;
        worst = std::min(worst, geometry::distance(e, f));
        if (worst <= bound) return worst;
      }
    }
    return worst;
  }

  /// The paths the ego could still take at step k: its committed one, or every one whose turn lies ahead.
  std::vector<int> paths_at(std::size_t k) const {
    const EgoRecord& r = w_.ego_record()[k];
    if (r.path >= 0) return {r.path};
    std::vector<int> out;
    for (std::size_t i = 0; i < w_.turn_s_m().size(); ++i) {
      if (w_.turn_s_m()[i] >= r.s_m - 1e-9) out.push_back(static_cast<int>(i));
    }
    if (out.empty()) out.push_back(static_cast<int>(w_.ego_paths().size()) - 1);
    return out;
  }

  const AvoidabilityParams& params() const { return params_; }
  const World& world() const { return w_; }

 private:
  const World& w_;
  double clearance_m_;
  AvoidabilityParams params_;
};

/// The family of motions on `paths`, the most promising first (braking hard, then holding back, ...).
std::vector<Motion> motion_family(const std::vector<int>& paths, const AvoidabilityParams& limits) {
  std::vector<double> accels{-limits.brake_mps2};
  for (double a = -6.0; a <= limits.max_accel_mps2 + 1e-9; a += 1.0) {
    if (a > -limits.brake_mps2 + 1e-9) accels.push_back(a);
  }
  constexpr double kTaus[] = {0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0};
  std::vector<Motion> out;
  for (int p : paths) {
    for (double a : accels) out.push_back({p, a, 0.0, a});
  }
  for (int p : paths) {
    for (double a1 : accels) {
      for (double tau : kTaus) {
        for (double a2 : accels) {
          if (a2 != a1) out.push_back({p, a1, tau, a2});
        }
      }
    }
  }
  return out;
}

std::string path_label(const World& w, int path) {
  return scene::is_single_path(w.path_family()) ? std::string("baseline") : intersection::ctp_path_name(path);
}

}  // namespace

std::optional<Avoidability> check_avoidability(const World& world, double clearance_m, const AvoidabilityParams& params) {
  const Search search(world, clearance_m, params);
  const auto event = search.first_event();
  if (!event) return std::nullopt;
  const auto [k_event, vehicle] = *event;
  Avoidability out;
  out.vehicle_id = world.vehicles()[vehicle].id;
  out.event_s = world.record_times_s()[k_event];
  std::size_t k0 = 0;
  while (k0 < k_event && !world.recorded_pose(k0, vehicle).present) ++k0;
  out.visible_s = world.record_times_s()[k0];

  const std::vector<Motion> family = motion_family(search.paths_at(k0), params);
  double best = -std::numeric_limits<double>::infinity();
  const Motion* best_motion = nullptr;
  for (const Motion& m : family) {
    ++out.motions;
    const double c = search.clearance_of(m, k0, best);
    if (c > best) {
      best = c;
      best_motion = &m;
    }
    if (!search.below(best)) break;  // one motion that keeps clear is proof enough
  }
  out.avoidable = best_motion != nullptr && !search.below(best);
  out.best_margin_m = std::isfinite(best) ? best : 0.0;
  if (best_motion != nullptr) {
    const Motion& m = *best_motion;
    char text[64];
    std::snprintf(text, sizeof text, ":%+.1f/%.2f/%+.1f", m.a1_mps2, m.tau_s, m.a2_mps2);
    out.motion = path_label(world, m.path) + text;
  }
  return out;
}

std::optional<Avoidability> label_episode(World& world, const AvoidabilityParams& params) {
  if (world.outcome() != Outcome::collision && !world.came_too_close()) return std::nullopt;
  world.extend_vehicle_record(world.time_s() + params.horizon_after_s);
  return check_avoidability(world, world.outcome() == Outcome::collision ? 0.0 : world.params().safe_distance_m, params);
}

}  // namespace ctp::sim
