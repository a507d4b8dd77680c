#include "ctp/intersection/turn.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "ctp/common/error.h"

namespace ctp::intersection {

using geometry::Path;
using geometry::PathBuilder;
using geometry::Pose2;
using geometry::unit;
using geometry::Vec2;
using geometry::wrap_angle;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::string fmt_num(double v) {
  std::ostringstream os;
  os.precision(4);
  os << v;
  return os.str();
}

// Intersection of the lines (p, heading a) and (q, heading b): returns the parameters t, u with
// p + t*unit(a) = q + u*unit(b). Precondition: not parallel.
std::pair<double, double> line_meet(Vec2 p, double a, Vec2 q, double b) {
  const Vec2 da = unit(a);
  const Vec2 db = unit(b);
  const double den = da.cross(db);
  const Vec2 w = q - p;
  return {w.cross(db) / den, w.cross(da) / den};
}

}  // namespace

std::vector<double> PathParams::candidate_ratios() const {
  if (!road_geometry_path || (!ratios.empty() && ratios.front() <= 0.0)) return ratios;
  std::vector<double> out(ratios.size() + 1, 0.0);  // not insert: GCC 12's -Wnull-dereference
  std::copy(ratios.begin(), ratios.end(), out.begin() + 1);
  return out;
}

void PathParams::check_relations(const std::string& where) const {
  for (std::size_t i = 1; i < ratios.size(); ++i) {
    if (!(ratios[i] > ratios[i - 1])) {
      throw FieldError(where + ".ratios[" + std::to_string(i) + "]", params::format_number(ratios[i]),
                       "expected ratios strictly increasing (previous " + params::format_number(ratios[i - 1]) + ")");
    }
  }
}

std::string ctp_path_name(int index) { return "ctp" + std::to_string(index + 1); }

CriticalZone critical_zone(const TurnSpec& turn) {
  CriticalZone z;
  z.turn_angle_rad = wrap_angle(turn.exit.heading_rad - turn.start.heading_rad);
  const double abs_turn = std::abs(z.turn_angle_rad);
  if (abs_turn < 30.0 * kDeg || abs_turn > 150.0 * kDeg) {
    throw GeometryError("critical zone: the exit heading differs from the start heading by " +
                        fmt_num(z.turn_angle_rad / kDeg) + " deg; expected a turn of 30 to 150 deg");
  }
  const auto [t, u] = line_meet(turn.start.position, turn.start.heading_rad, turn.exit.position, turn.exit.heading_rad);
  if (!(t > 0.0)) {
    throw GeometryError("critical zone: the target lane lies " + fmt_num(t) +
                        " m along the approach from the start of the turn; expected it ahead (> 0)");
  }
  if (!(u <= 1e-9)) {
    throw GeometryError("critical zone: the exit point E lies " + fmt_num(-u) +
                        " m before the corner C on the target lane; expected it after C");
  }
  z.A = turn.start.position;
  z.B = turn.start_divider;
  z.C = z.A + unit(turn.start.heading_rad) * t;
  z.D = turn.exit_divider;
  z.E = turn.exit.position;
  z.L_m = t;
  z.exit_span_m = -u;
  const Vec2 h1 = unit(turn.exit.heading_rad);
  z.square = {z.A, z.C, z.C + h1 * z.L_m, z.A + h1 * z.L_m};
  z.polygon = {z.A, z.C, z.E, z.D, z.B};
  return z;
}

namespace {

/// A turn of signed angle `theta` through an arc of radius `radius_m`, entered and left through
/// clothoid transitions of `transition_m` (none for 0): each transition turns the heading by
/// transition_m / (2 radius), the arc the rest.
void add_turn(PathBuilder& b, double radius_m, double theta, double transition_m) {
  const double sign = theta >= 0.0 ? 1.0 : -1.0;
  const double k = sign / radius_m;
  b.spiral(transition_m, 0.0, k);
  b.arc(radius_m, theta - sign * transition_m / radius_m);
  b.spiral(transition_m, k, 0.0);
}

/// The tangent length of that turn: from its start to where its exit tangent meets the entry line.
double turn_tangent_m(double radius_m, double theta, double transition_m) {
  PathBuilder b(Pose2{{0.0, 0.0}, 0.0});
  add_turn(b, radius_m, theta, transition_m);
  const Pose2 end = b.current();
  const auto [t, u] = line_meet({0.0, 0.0}, 0.0, end.position, end.heading_rad);
  (void)u;
  return t;
}

/// The arc radius whose turn, with its transitions, has tangent length `tangent_m` (as the paper's
/// plain arc of radius tangent / tan(theta / 2) has): the turn starts at the CTP and ends on the
/// target lane. Throws GeometryError when even the sharpest arc (no arc between the transitions)
/// needs more room.
double transition_radius(double theta, double tangent_m, double transition_m, const std::string& name) {
  double lo = transition_m / std::abs(theta);  // the transitions alone make the turn
  if (turn_tangent_m(lo, theta, transition_m) > tangent_m) {
    throw GeometryError(name + ": the turn's clothoid transitions (paths.transition_m = " + fmt_num(transition_m) +
                        " m) need " + fmt_num(turn_tangent_m(lo, theta, transition_m)) + " m before the corner, and it has " +
                        fmt_num(tangent_m) + " m; use shorter transitions or a smaller critical ratio");
  }
  double hi = std::max(2.0 * lo, 2.0 * tangent_m / std::tan(std::abs(theta) / 2.0));
  for (int i = 0; i < 100 && hi - lo > 1e-10; ++i) {
    const double mid = 0.5 * (lo + hi);
    (turn_tangent_m(mid, theta, transition_m) < tangent_m ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

/// The transition of a turn with tangent length `tangent_m`: paths.transition_m, at most a third of
/// the tangent length, and shortened as far as needed for the arc between the transitions to keep
/// paths.min_turn_radius_m (a transition tightens the arc: the turn must still start at its CTP
/// and end on the target lane); 0 if even the plain arc is too tight (the caller reports it).
double transition_length(double theta, double tangent_m, const PathParams& params) {
  double hi = std::min(params.transition_m, tangent_m / 3.0);
  if (!(hi > 0.0)) return 0.0;
  const auto radius_with = [&](double lc) { return transition_radius(theta, tangent_m, lc, ""); };
  if (radius_with(hi) >= params.min_turn_radius_m) return hi;
  if (tangent_m / std::tan(std::abs(theta) / 2.0) < params.min_turn_radius_m) return 0.0;
  double lo = 0.0;
  for (int i = 0; i < 60 && hi - lo > 1e-6; ++i) {
    const double mid = 0.5 * (lo + hi);
    (radius_with(mid) >= params.min_turn_radius_m ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace

TurnPaths build_turn_paths(const TurnSpec& turn, const PathParams& params) {
  params.validate();
  TurnPaths out;
  out.zone = critical_zone(turn);
  const CriticalZone& z = out.zone;
  const double theta = z.turn_angle_rad;
  const double tan_half = std::tan(std::abs(theta) / 2.0);
  const Vec2 h0 = unit(turn.start.heading_rad);
  const Vec2 h1 = unit(turn.exit.heading_rad);
  out.goal = z.E + h1 * params.goal_beyond_exit_m;
  // Distance from the corner C to the goal along the target lane.
  const double corner_to_goal = (out.goal - z.C).dot(h1);

  struct Built {
    Path path;
    double radius_m, transition_m;
  };
  auto make = [&](double straight_m, double tangent_m, const std::string& name) {
    const double transition = transition_length(theta, tangent_m, params);
    const double radius = transition > 0.0 ? transition_radius(theta, tangent_m, transition, name) : tangent_m / tan_half;
    if (radius < params.min_turn_radius_m) {
      throw GeometryError(name + ": radius " + fmt_num(radius) + " m is below paths.min_turn_radius_m = " +
                          fmt_num(params.min_turn_radius_m) + " m; use a smaller critical ratio or a larger intersection");
    }
    const double rest = corner_to_goal - tangent_m;
    if (rest < -1e-9) {
      throw GeometryError(name + ": the turn ends " + fmt_num(-rest) +
                          " m past the goal on the target lane; the path cannot reach the goal lane (increase "
                          "paths.goal_beyond_exit_m or the critical ratio)");
    }
    PathBuilder b(turn.start);
    b.line(straight_m);
    add_turn(b, radius, theta, transition);
    return Built{b.line(std::max(rest, 0.0)).build(), radius, transition};
  };

  const std::vector<double> ratios = params.candidate_ratios();
  for (std::size_t i = 0; i < ratios.size(); ++i) {
    const double c = ratios[i];
    Ctp ctp;
    ctp.index = static_cast<int>(i) + 1;
    ctp.ratio = c;
    ctp.distance_m = c * z.L_m;
    ctp.position = z.A + h0 * ctp.distance_m;
    Built built = make(ctp.distance_m, (1.0 - c) * z.L_m, ctp_path_name(ctp.index - 1));
    ctp.radius_m = built.radius_m;
    ctp.transition_m = built.transition_m;
    out.ctps.push_back(ctp);
    out.candidates.push_back(std::move(built.path));
  }
  Built base = make(0.0, z.L_m, "baseline");
  out.baseline = std::move(base.path);
  out.baseline_radius_m = base.radius_m;
  return out;
}

Path route_path(const Pose2& entry, const Pose2& exit, double beyond_m) {
  const double theta = wrap_angle(exit.heading_rad - entry.heading_rad);
  PathBuilder b(entry);
  if (std::abs(theta) < 1e-9) {
    // Straight through: an S-bend of two opposite arcs absorbs any lateral offset between the lanes.
    const Vec2 h = unit(entry.heading_rad);
    const Vec2 rel = exit.position - entry.position;
    const double along = rel.dot(h);
    const double lateral = h.cross(rel);
    if (!(along > 0.0)) throw GeometryError("route: the exit lies behind the entry");
    if (std::abs(lateral) < 1e-9) {
      b.line(along);
    } else {
      const double half = 2.0 * std::atan(std::abs(lateral) / along);  // sweep of each arc
      const double radius = along / (2.0 * std::sin(half));
      const double sign = lateral > 0.0 ? 1.0 : -1.0;
      b.arc(radius, sign * half).arc(radius, -sign * half);
    }
    b.line(beyond_m);
    return b.build();
  }
  if (std::abs(theta) > std::numbers::pi - 1e-6) throw GeometryError("route: U-turns are not supported");
  const auto [t, u] = line_meet(entry.position, entry.heading_rad, exit.position, exit.heading_rad);
  if (!(t > 0.0) || !(u <= 1e-9)) {
    throw GeometryError("route: the entry and exit lanes do not meet ahead of the entry and behind the exit");
  }
  const double tangent = std::min(t, -u);
  const double radius = tangent / std::tan(std::abs(theta) / 2.0);
  b.line(t - tangent).arc(radius, theta).line(-u - tangent + beyond_m);
  return b.build();
}

}  // namespace ctp::intersection
