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

  auto make = [&](double straight_m, double tangent_m, const std::string& name) {
    const double radius = tangent_m / tan_half;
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
    return std::pair{PathBuilder(turn.start).line(straight_m).arc(radius, theta).line(std::max(rest, 0.0)).build(),
                     radius};
  };

  for (std::size_t i = 0; i < params.ratios.size(); ++i) {
    const double c = params.ratios[i];
    Ctp ctp;
    ctp.index = static_cast<int>(i) + 1;
    ctp.ratio = c;
    ctp.distance_m = c * z.L_m;
    ctp.position = z.A + h0 * ctp.distance_m;
    auto [path, radius] = make(ctp.distance_m, (1.0 - c) * z.L_m, ctp_path_name(ctp.index - 1));
    ctp.radius_m = radius;
    out.ctps.push_back(ctp);
    out.candidates.push_back(std::move(path));
  }
  auto [base, base_radius] = make(0.0, z.L_m, "baseline");
  out.baseline = std::move(base);
  out.baseline_radius_m = base_radius;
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
