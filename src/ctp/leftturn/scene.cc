#include "ctp/leftturn/scene.h"

#include <algorithm>
#include <cmath>

#include "ctp/common/error.h"

namespace ctp::lt {

using geom::Vec2;

Scene::Scene(const ix::Intersection& intersection, PathFamily family, VehicleSize ego_size)
    : intersection_(intersection), turn_(intersection.ego_paths()), family_(family), ego_size_(ego_size) {
  const Vec2 A = turn_.zone.A;
  const Vec2 h1 = geom::unit(intersection_.ego_turn().exit.heading_rad);
  auto make = [&](std::string name, const geom::Path& p, double turn_s) {
    EgoPath e;
    e.name = std::move(name);
    e.path = p;
    e.table = geom::SampledPath(p, 0.25);
    e.turn_s_m = turn_s;
    e.goal_s_m = p.length_m();
    // The exit: where the path passes E along the target lane (its last segment is on that lane).
    const double to_goal = (turn_.goal - turn_.zone.E).dot(h1);
    e.exit_s_m = std::max(turn_s, p.length_m() - to_goal);
    (void)A;
    return e;
  };
  if (family == PathFamily::ctp) {
    for (std::size_t i = 0; i < turn_.candidates.size(); ++i) {
      ego_.push_back(make("ctp" + std::to_string(i + 1), turn_.candidates[i], turn_.ctps[i].distance_m));
    }
  } else {
    ego_.push_back(make("baseline", turn_.baseline, 0.0));
  }
  others_.reserve(kMaxOthers);
}

int Scene::add_vehicle(ix::Arm approach, int lane, VehicleSize size) {
  if (num_others() >= kMaxOthers) {
    throw InvalidInputError("at most " + std::to_string(kMaxOthers) + " other vehicles are supported");
  }
  if (approach == intersection_.spec().ego_approach) {
    throw InvalidInputError("a vehicle on the ego's own approach (" + std::string(ix::to_string(approach)) +
                            ") is not an oncoming vehicle");
  }
  OtherVehicle v;
  v.approach = approach;
  v.lane = lane;
  v.size = size;
  v.conflicts.resize(ego_.size());
  const double d = intersection_.spec().paths.conflict_distance_m;
  bool any = false;
  for (int i = 0; i < kIntentions; ++i) {
    const auto it = ix::kIntentions[static_cast<std::size_t>(i)];
    const ix::Arm exit = ix::Intersection::exit_arm(approach, it);
    if (intersection_.spec().arm(exit).lanes_out == 0) continue;
    const ix::Route r = intersection_.route_from(approach, lane, it);
    v.possible[static_cast<std::size_t>(i)] = true;
    v.routes[static_cast<std::size_t>(i)] = r.path;
    v.tables[static_cast<std::size_t>(i)] = geom::SampledPath(r.path, 0.25);
    for (std::size_t p = 0; p < ego_.size(); ++p) {
      v.conflicts[p][static_cast<std::size_t>(i)] = ix::conflict_regions(ego_[p].path, r.path, d, 0.1);
    }
    any = true;
  }
  if (!any) throw InvalidInputError("the vehicle on the " + std::string(ix::to_string(approach)) + " arm has no exit");
  for (int i = 0; i < kIntentions; ++i) v.prior[static_cast<std::size_t>(i)] = v.possible[static_cast<std::size_t>(i)] ? 1.0 : 0.0;
  others_.push_back(std::move(v));
  return num_others() - 1;
}

void Scene::set_appearance(int i, int step, double s_m, double v_mps, std::array<double, kIntentions> prior) {
  OtherVehicle& v = others_.at(static_cast<std::size_t>(i));
  v.appear_step = step;
  v.appear_s_m = s_m;
  v.appear_v_mps = v_mps;
  for (int k = 0; k < kIntentions; ++k) {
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

geom::Footprint Scene::ego_footprint(int path, double s_m) const {
  return {ego_point(path, s_m), ego_tangent(path, s_m), ego_size_.length_m, ego_size_.width_m};
}

geom::Footprint Scene::other_footprint(int vehicle, int intention, double s_m) const {
  const OtherVehicle& v = others_[static_cast<std::size_t>(vehicle)];
  const auto& t = v.tables[static_cast<std::size_t>(intention)];
  return {t.point_at(s_m), t.tangent_at(s_m), v.size.length_m, v.size.width_m};
}

Vec2 Scene::marching_xy(Vec2 world) const {
  const geom::Pose2 start = intersection_.ego_turn().start;
  const Vec2 fwd = geom::unit(start.heading_rad);
  const Vec2 rel = world - turn_.zone.A;
  // -x is the side the ego turns to: its left for a left turn.
  const double turn_sign = turn_.zone.turn_angle_rad > 0.0 ? 1.0 : -1.0;
  return {-turn_sign * fwd.left().dot(rel), fwd.dot(rel)};
}

}  // namespace ctp::lt
