#include "ctp/intersection/intersection.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "ctp/common/error.h"

namespace ctp::intersection {

using geometry::Pose2;
using geometry::Vec2;

namespace {

std::string num(double v) {
  std::ostringstream os;
  os.precision(4);
  os << v;
  return os.str();
}

std::string arm_field(Arm a, const char* field) { return "arms." + std::string(to_string(a)) + "." + field; }

double heading_of(Vec2 v) { return std::atan2(v.y, v.x); }

}  // namespace

void ArmSpec::check_relations(const std::string& where) const {
  if (lanes_in + lanes_out == 0) throw FieldError(where, "expected at least one lane");
}

void IntersectionSpec::validate(const std::string& where) const {
  const auto at = [&](const std::string& field) { return params::join_path(where, field); };
  if (site) {
    if (traffic != TrafficSide::right) throw FieldError(at("traffic"), "a map site is right-hand traffic");
    if (site->arm_names[static_cast<int>(ego_approach)].empty()) {
      throw FieldError(at("site"), "the ego's approach (" + std::string(to_string(ego_approach)) + ") has no name");
    }
    paths.validate(at("paths"));
    return;
  }
  for (Arm a : kArms) params::validate(arm(a), at("arms." + std::string(to_string(a))));
  params::validate(*this, where);
  const ArmSpec& ego = arm(ego_approach);
  if (ego.lanes_in == 0) {
    throw FieldError(at(arm_field(ego_approach, "lanes_in")), "0",
                     "the ego approaches on the " + std::string(to_string(ego_approach)) + " arm, which needs at least one inbound lane");
  }
  if (ego_lane < 0 || ego_lane >= ego.lanes_in) {
    throw FieldError(at("ego.lane"), std::to_string(ego_lane),
                     "the " + std::string(to_string(ego_approach)) + " arm has " + std::to_string(ego.lanes_in) +
                         " inbound lane(s); expected 0 to " + std::to_string(ego.lanes_in - 1));
  }
  paths.validate(at("paths"));
}

Intersection::Intersection(IntersectionSpec spec) : spec_(std::move(spec)) {
  spec_.validate();
  if (spec_.site) return;  // measured geometry: no stop lines or lanes to resolve
  for (Arm a : kArms) {
    const Vec2 ua = out_direction(a);
    double edge = 0.0;
    for (Arm p : kArms) {
      const Vec2 up = out_direction(p);
      if (std::abs(up.dot(ua)) > 0.5) continue;  // same road
      const ArmSpec& ps = spec_.arm(p);
      // Inbound lanes of p lie on side() * left(up); does that side face arm a?
      const bool inbound_faces_a = side() * up.left().dot(ua) > 0.0;
      edge = std::max(edge, (inbound_faces_a ? ps.lanes_in : ps.lanes_out) * ps.lane_width_m);
    }
    const int i = static_cast<int>(a);
    crossing_edge_m_[i] = edge;
    const auto& given = spec_.arm(a).stop_line_m;
    if (given && *given < edge) {
      throw InvalidInputError(arm_field(a, "stop_line_m") + " = " + num(*given) + ": expected at least " + num(edge) +
                              " m, the edge of the crossing road");
    }
    stop_line_m_[i] = given ? *given : edge + spec_.stop_line_setback_m;
  }
  const Arm target = exit_arm(spec_.ego_approach, crossing_turn());
  const ArmSpec& t = spec_.arm(target);
  if (spec_.ego_target_lane < 0 || spec_.ego_target_lane >= t.lanes_out) {
    throw InvalidInputError("ego.target_lane = " + std::to_string(spec_.ego_target_lane) + ": the " +
                            std::string(to_string(target)) + " arm, where the turn leads, has " +
                            std::to_string(t.lanes_out) + " outbound lane(s); expected 0 to " +
                            std::to_string(t.lanes_out - 1));
  }
}

Vec2 Intersection::out_direction(Arm arm) {
  switch (arm) {
    case Arm::north: return {0.0, 1.0};
    case Arm::east: return {1.0, 0.0};
    case Arm::south: return {0.0, -1.0};
    case Arm::west: return {-1.0, 0.0};
  }
  return {};
}

Arm Intersection::exit_arm(Arm from, Intention intention) {
  const Vec2 travel = -out_direction(from);
  Vec2 out = travel;
  if (intention == Intention::left) out = travel.left();
  if (intention == Intention::right) out = -travel.left();
  for (Arm a : kArms) {
    if (out_direction(a).dot(out) > 0.5) return a;
  }
  return from;
}

Pose2 Intersection::entry_pose(Arm arm, int lane) const {
  const Vec2 u = out_direction(arm);
  const double w = spec_.arm(arm).lane_width_m;
  const Vec2 p = u * stop_line_m(arm) + u.left() * (side() * (lane + 0.5) * w);
  return {p, heading_of(-u)};
}

Pose2 Intersection::exit_pose(Arm arm, int lane) const {
  const Vec2 u = out_direction(arm);
  const double w = spec_.arm(arm).lane_width_m;
  const Vec2 p = u * stop_line_m(arm) - u.left() * (side() * (lane + 0.5) * w);
  return {p, heading_of(u)};
}

Vec2 Intersection::divider_point(Arm arm) const { return out_direction(arm) * stop_line_m(arm); }

TurnSpec Intersection::ego_turn() const {
  if (spec_.site) return spec_.site->ego_turn;
  const Arm target = exit_arm(spec_.ego_approach, crossing_turn());
  return {entry_pose(spec_.ego_approach, spec_.ego_lane), divider_point(spec_.ego_approach),
          exit_pose(target, spec_.ego_target_lane), divider_point(target)};
}

TurnPaths Intersection::ego_paths() const { return build_turn_paths(ego_turn(), spec_.paths); }

std::vector<Route> Intersection::routes() const {
  std::vector<Route> out;
  if (spec_.site) {
    for (Arm a : kArms) {
      if (a == spec_.ego_approach) continue;
      for (Intention it : kIntentions) {
        if (has_route(a, it)) out.push_back(route_from(a, 0, it));
      }
    }
    return out;
  }
  for (Arm a : kArms) {
    if (a == spec_.ego_approach) continue;
    const ArmSpec& in = spec_.arm(a);
    if (in.lanes_in == 0) continue;
    for (Intention it : kIntentions) {
      const Arm e = exit_arm(a, it);
      const ArmSpec& ex = spec_.arm(e);
      if (ex.lanes_out == 0) continue;
      // The easy turn (right in right-hand traffic) keeps to the outermost lanes.
      const bool outer = it == (spec_.traffic == TrafficSide::right ? Intention::right : Intention::left);
      Route r;
      r.name = "oncoming_" + std::string(to_string(a)) + "_" + std::string(to_string(it));
      r.approach = a;
      r.intention = it;
      r.exit_arm = e;
      r.entry_lane = outer ? in.lanes_in - 1 : 0;
      r.exit_lane = outer ? ex.lanes_out - 1 : 0;
      r.path = route_path(entry_pose(a, r.entry_lane), exit_pose(e, r.exit_lane), spec_.arm_length_m);
      out.push_back(std::move(r));
    }
  }
  return out;
}

bool Intersection::has_route(Arm approach, Intention intention) const {
  if (spec_.site) return spec_.site->routes[static_cast<int>(approach)][static_cast<int>(intention)].has_value();
  return spec_.arm(approach).lanes_in > 0 && spec_.arm(exit_arm(approach, intention)).lanes_out > 0;
}

Route Intersection::route_from(Arm approach, int lane, Intention intention) const {
  if (spec_.site) {
    const SiteGeometry& g = *spec_.site;
    const std::string& arm_name = g.arm_names[static_cast<int>(approach)];
    const std::string where = "the " + std::string(to_string(approach)) + " arm" +
                              (arm_name.empty() ? std::string(" (no approach of ") + g.source + ")"
                                                : " (approach " + arm_name + " of " + g.source + ")");
    if (lane != 0) throw InvalidInputError("lane " + std::to_string(lane) + " of " + where + ": a map arm has lane 0 only");
    const auto& path = g.routes[static_cast<int>(approach)][static_cast<int>(intention)];
    if (!path) {
      std::string have;
      for (Intention it : kIntentions) {
        if (g.routes[static_cast<int>(approach)][static_cast<int>(it)]) have += (have.empty() ? "" : ", ") + std::string(to_string(it));
      }
      throw InvalidInputError("no " + std::string(to_string(intention)) + " movement from " + where + "; it has " +
                              (have.empty() ? std::string("none") : have));
    }
    Route r;
    r.name = "oncoming_" + std::string(to_string(approach)) + "_" + std::string(to_string(intention));
    r.approach = approach;
    r.intention = intention;
    r.exit_arm = exit_arm(approach, intention);
    r.path = *path;
    return r;
  }
  const ArmSpec& in = spec_.arm(approach);
  if (lane < 0 || lane >= in.lanes_in) {
    throw InvalidInputError("lane " + std::to_string(lane) + " of the " + std::string(to_string(approach)) +
                            " arm: it has " + std::to_string(in.lanes_in) + " inbound lane(s)");
  }
  const Arm e = exit_arm(approach, intention);
  const ArmSpec& ex = spec_.arm(e);
  if (ex.lanes_out == 0) {
    throw InvalidInputError("the " + std::string(to_string(e)) + " arm has no outbound lane for a " +
                            std::string(to_string(intention)) + " turn from the " + std::string(to_string(approach)));
  }
  Route r;
  r.name = "oncoming_" + std::string(to_string(approach)) + "_" + std::string(to_string(intention));
  r.approach = approach;
  r.intention = intention;
  r.exit_arm = e;
  r.entry_lane = lane;
  r.exit_lane = std::min(lane, ex.lanes_out - 1);
  r.path = route_path(entry_pose(approach, r.entry_lane), exit_pose(e, r.exit_lane), spec_.arm_length_m);
  return r;
}

std::vector<std::array<Vec2, 4>> Intersection::road_surfaces() const {
  if (spec_.site) return spec_.site->surfaces;
  std::vector<std::array<Vec2, 4>> out;
  for (Arm a : kArms) {
    const ArmSpec& s = spec_.arm(a);
    const Vec2 u = out_direction(a);
    const Vec2 l = u.left() * side();
    const double far = stop_line_m(a) + spec_.arm_length_m;
    const double in_w = s.lanes_in * s.lane_width_m;
    const double out_w = s.lanes_out * s.lane_width_m;
    out.push_back({l * in_w, u * far + l * in_w, u * far - l * out_w, l * -out_w});
  }
  return out;
}

std::vector<Marking> Intersection::markings() const {
  if (spec_.site) return spec_.site->markings;
  std::vector<Marking> out;
  for (Arm a : kArms) {
    const ArmSpec& s = spec_.arm(a);
    const Vec2 u = out_direction(a);
    const Vec2 l = u.left() * side();
    const double near = crossing_edge_m(a);
    const double far = stop_line_m(a) + spec_.arm_length_m;
    const double w = s.lane_width_m;
    if (s.lanes_in > 0 && s.lanes_out > 0) out.push_back({Marking::Kind::centre_line, u * near, u * far});
    for (int k = 1; k < s.lanes_in; ++k) out.push_back({Marking::Kind::lane_line, u * near + l * (k * w), u * far + l * (k * w)});
    for (int k = 1; k < s.lanes_out; ++k) out.push_back({Marking::Kind::lane_line, u * near - l * (k * w), u * far - l * (k * w)});
    out.push_back({Marking::Kind::edge, u * near + l * (s.lanes_in * w), u * far + l * (s.lanes_in * w)});
    out.push_back({Marking::Kind::edge, u * near - l * (s.lanes_out * w), u * far - l * (s.lanes_out * w)});
    if (s.lanes_in > 0) {
      const double sl = stop_line_m(a);
      out.push_back({Marking::Kind::stop_line, u * sl, u * sl + l * (s.lanes_in * w)});
    }
  }
  return out;
}

}  // namespace ctp::intersection
