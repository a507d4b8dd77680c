#include "ctp/interaction/intention_eval.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>

#include "ctp/common/error.h"
#include "ctp/interaction/passage.h"
#include "ctp/maps/map_site.h"
#include "ctp/maps/map_turns.h"
#include "ctp/scene/perception.h"

namespace ctp::interaction {

namespace {

constexpr std::size_t kIntentions = scene::kNumIntentions;

void floor_and_normalise(IntentionProbs& p, const std::array<bool, kIntentions>& possible, double floor) {
  double sum = 0.0;
  for (std::size_t k = 0; k < kIntentions; ++k) {
    p[k] = possible[k] ? std::max(p[k], floor) : 0.0;
    sum += p[k];
  }
  for (double& x : p) x /= sum;
}

/// The stop line's frame of a vehicle's routes: every route of an arm starts at one entry pose.
struct LineFrame {
  geometry::Vec2 origin;
  geometry::Vec2 along;
  double distance_m(geometry::Vec2 p) const { return -(p - origin).dot(along); }
};

/// The straight route's start, else the left's, else the right's (the order of the map site's
/// shared entry pose; with lane routes, the straight lane's stop line).
LineFrame line_frame(const scene::OtherVehicle& v) {
  for (std::size_t k : {std::size_t{1}, std::size_t{0}, std::size_t{2}}) {
    if (v.possible[k]) return {v.routes[k].point_at(0.0), geometry::unit(v.routes[k].heading_at(0.0))};
  }
  throw Error("intention evaluation: a vehicle without a route");
}

/// Where the track crosses its stop line: seconds from sample `begin` and the distance travelled
/// from it (both interpolated).
struct LineCrossing {
  double time_s = 0.0;
  double travelled_m = 0.0;
};
std::optional<LineCrossing> line_crossing(const Track& track, const LineFrame& f, std::size_t begin, std::size_t end) {
  double travelled = 0.0;
  for (std::size_t j = begin + 1; j <= end; ++j) {
    const geometry::Vec2 p0 = track.samples[j - 1].position, p1 = track.samples[j].position;
    const double d0 = f.distance_m(p0);
    const double d1 = f.distance_m(p1);
    if (d0 > 0.0 && d1 <= 0.0) {
      const double frac = d0 / (d0 - d1);
      return LineCrossing{(static_cast<double>(j - 1 - begin) + frac) * kTrackDt_s, travelled + frac * (p1 - p0).norm()};
    }
    travelled += (p1 - p0).norm();
  }
  return std::nullopt;
}

scene::PerceivedVehicle perceive(const Track& track, std::size_t j, intersection::Arm arm) {
  const TrackSample& s = track.samples[j];
  scene::PerceivedVehicle pv;
  pv.id = static_cast<int>(track.track_id);
  pv.approach = arm;
  pv.lane = 0;
  pv.position = s.position;
  pv.speed_mps = s.velocity.norm();
  pv.size = {track.length_m, track.width_m};
  return pv;
}

}  // namespace

IntentionProbs nearest_route_probs(const scene::OtherVehicle& v, geometry::Vec2 xy, double psi_rad,
                                   const IntentionEvalParams& params, double floor) {
  std::array<double, kIntentions> cost{};
  double best = 1e300;
  for (std::size_t k = 0; k < kIntentions; ++k) {
    if (!v.possible[k]) continue;
    const geometry::FrenetPoint f = v.routes[k].to_frenet(xy);
    const double dpsi = geometry::wrap_angle(psi_rad - v.routes[k].heading_at(f.s_m));
    const double zd = f.d_m / params.nearest_lateral_sigma_m;
    const double zpsi = dpsi / params.nearest_heading_sigma_rad;
    cost[k] = 0.5 * (zd * zd + zpsi * zpsi);
    best = std::min(best, cost[k]);
  }
  IntentionProbs p{};
  for (std::size_t k = 0; k < kIntentions; ++k) p[k] = v.possible[k] ? std::exp(best - cost[k]) : 0.0;
  floor_and_normalise(p, v.possible, floor);
  return p;
}

namespace {

/// Where observation starts: start_distance_m before the line, or earlier where the vehicle was
/// still on this approach (within kApproachHalfWidth_m of its line, no farther than the start and
/// not moving away: it may come from another road or junction).
std::size_t first_sample(const Track& track, const LineFrame& frame, std::size_t entry, std::size_t end, const IntentionEvalParams& params) {
  constexpr double kApproachHalfWidth_m = 10.0;
  std::size_t first = std::min(entry, end);
  while (first > 0) {
    const geometry::Vec2 p = track.samples[first - 1].position;
    const double d = frame.distance_m(p);
    const double lateral = std::abs(frame.along.cross(p - frame.origin));
    if (d > params.start_distance_m || lateral > kApproachHalfWidth_m ||
        d < frame.distance_m(track.samples[first].position) - 0.5) {
      break;
    }
    --first;
  }
  return first;
}

/// The lane whose entry line (through its entry pose, along its heading) passes nearest `p`.
const LaneScene* nearest_lane(std::span<const LaneScene> lanes, geometry::Vec2 p) {
  const LaneScene* best = nullptr;
  double best_m = 1e300;
  for (const LaneScene& l : lanes) {
    const double off_m = std::abs(geometry::unit(l.entry.heading_rad).cross(p - l.entry.position));
    if (off_m < best_m) {
      best_m = off_m;
      best = &l;
    }
  }
  return best;
}

}  // namespace

std::optional<std::vector<IntentionSnapshot>> observe_track(const scene::Scene& base, intersection::Arm arm, const Track& track,
                                                            std::size_t entry, std::size_t end,
                                                            const leftturn::FilterParams& filter,
                                                            const IntentionEvalParams& params, std::string* why,
                                                            std::span<const LaneScene> lanes) {
  if (track.samples.size() < 2 || entry >= track.samples.size()) {
    *why = "a track of fewer than two samples, or no entry sample";
    return std::nullopt;
  }
  end = std::min(end, track.samples.size() - 1);
  const scene::Scene* chosen = &base;
  if (!lanes.empty()) {
    // The lane it is in where it is first observed (on the base scene's frame, the site's line).
    scene::Scene probe = base;
    const int i = probe.add_vehicle(arm, 0, {track.length_m, track.width_m});
    const std::size_t first = first_sample(track, line_frame(probe.other(i)), entry, end, params);
    if (const LaneScene* l = nearest_lane(lanes, track.samples[first].position); l != nullptr && l->scene != nullptr) chosen = l->scene;
  }
  scene::Scene scene = *chosen;
  leftturn::IntentionFilter f(filter);
  scene::PerceivedVehicle pv = perceive(track, entry, arm);
  const int i = scene.add_vehicle(pv.approach, pv.lane, pv.size);
  const scene::OtherVehicle& v = scene.other(i);
  const LineFrame frame = line_frame(v);
  const std::size_t first = first_sample(track, frame, entry, end, params);
  if (frame.distance_m(track.samples[first].position) <= 0.0) {
    *why = "first seen past its stop line";
    return std::nullopt;
  }
  const std::optional<LineCrossing> crossing = line_crossing(track, frame, first, end);
  if (!crossing) {
    *why = "never reaches its stop line";
    return std::nullopt;
  }
  const auto stride = static_cast<std::size_t>(std::max(1.0, std::round(params.observe_step_s / kTrackDt_s)));
  const double step_s = static_cast<double>(stride) * kTrackDt_s;
  std::vector<IntentionSnapshot> out;
  double travelled_m = 0.0;  // from sample `first` to sample j
  for (std::size_t j = first; j <= end; j += stride) {
    if (j > first) {
      for (std::size_t k = j - stride + 1; k <= j; ++k) travelled_m += (track.samples[k].position - track.samples[k - 1].position).norm();
    }
    pv = perceive(track, j, arm);
    if (j == first) {
      std::array<double, kIntentions> prior = v.prior;
      prior[0] *= params.filter_prior_left;
      prior[1] *= params.filter_prior_straight;
      prior[2] *= params.filter_prior_right;
      f.add(scene, i, pv.position, pv.speed_mps, prior);
    } else {
      f.update(scene, i, pv.position, pv.speed_mps, step_s);
    }
    IntentionSnapshot s;
    s.sample = j;
    // Before the line: along the approach; past it: the distance driven since (a turn leaves the
    // approach's direction).
    s.time_to_line_s = crossing->time_s - static_cast<double>(j - first) * kTrackDt_s;
    s.distance_m = s.time_to_line_s > 0.0 ? std::max(0.0, frame.distance_m(pv.position)) : -(travelled_m - crossing->travelled_m);
    s.speed_mps = pv.speed_mps;
    s.p[static_cast<std::size_t>(Predictor::filter)] = f.track(i).p;
    s.p[static_cast<std::size_t>(Predictor::nearest)] =
        nearest_route_probs(v, pv.position, track.samples[j].psi_rad, params, filter.min_prob);
    out.push_back(s);
  }
  return out;
}

std::vector<Checkpoint> default_checkpoints() {
  std::vector<Checkpoint> c;
  for (double d : {40.0, 30.0, 25.0, 20.0, 15.0, 10.0, 7.5, 5.0, 3.0, 2.0, 1.0, 0.0, -2.0, -5.0, -10.0}) {
    c.push_back({CheckpointAxis::distance, d});
  }
  for (double t : {8.0, 6.0, 5.0, 4.0, 3.0, 2.0, 1.0, 0.5, 0.0}) c.push_back({CheckpointAxis::time, t});
  return c;
}

std::optional<std::size_t> snapshot_at(const std::vector<IntentionSnapshot>& s, const Checkpoint& c) {
  auto value = [&](const IntentionSnapshot& x) { return c.axis == CheckpointAxis::distance ? x.distance_m : x.time_to_line_s; };
  if (s.empty() || value(s.front()) < c.at) return std::nullopt;
  for (std::size_t k = 0; k < s.size(); ++k) {
    if (value(s[k]) <= c.at) return k;
  }
  return std::nullopt;
}

double top_credit(const IntentionProbs& p, const std::array<bool, kIntentions>& possible, int truth) {
  double best = -1.0;
  for (std::size_t k = 0; k < kIntentions; ++k) {
    if (possible[k]) best = std::max(best, p[k]);
  }
  const double tol = 1e-9 * std::max(best, 1e-300);
  int tied = 0;
  for (std::size_t k = 0; k < kIntentions; ++k) {
    if (possible[k] && p[k] >= best - tol) ++tied;
  }
  const auto t = static_cast<std::size_t>(truth);
  return possible[t] && p[t] >= best - tol ? 1.0 / tied : 0.0;
}

std::vector<ReliabilityBin> reliability_bins(std::span<const Outcome> outcomes, int bins) {
  if (bins < 1) throw Error("reliability_bins: at least one bin");
  std::vector<ReliabilityBin> out(static_cast<std::size_t>(bins));
  std::vector<double> hits(out.size(), 0.0);
  for (std::size_t b = 0; b < out.size(); ++b) {
    out[b].p_lo = static_cast<double>(b) / bins;
    out[b].p_hi = static_cast<double>(b + 1) / bins;
  }
  for (const Outcome& o : outcomes) {
    for (std::size_t k = 0; k < kIntentions; ++k) {
      if (!o.possible[k]) continue;
      const auto b = static_cast<std::size_t>(std::clamp(static_cast<int>(std::floor(o.p[k] * bins)), 0, bins - 1));
      ++out[b].count;
      out[b].mean_p += o.p[k];
      hits[b] += static_cast<int>(k) == o.truth ? 1.0 : 0.0;
    }
  }
  for (std::size_t b = 0; b < out.size(); ++b) {
    if (out[b].count == 0) continue;
    out[b].mean_p /= out[b].count;
    out[b].frequency = hits[b] / out[b].count;
  }
  return out;
}

double calibration_error(std::span<const ReliabilityBin> bins) {
  double total = 0.0, err = 0.0;
  for (const ReliabilityBin& b : bins) {
    total += b.count;
    err += b.count * std::abs(b.mean_p - b.frequency);
  }
  return total > 0.0 ? err / total : 0.0;
}

std::vector<Outcome> outcomes_at(const std::vector<EvaluatedVehicle>& vehicles, const Checkpoint& c, Predictor predictor) {
  std::vector<Outcome> out;
  for (const EvaluatedVehicle& v : vehicles) {
    const auto k = snapshot_at(v.snapshots, c);
    if (!k) continue;
    out.push_back({v.snapshots[*k].p[static_cast<std::size_t>(predictor)], v.possible, v.truth});
  }
  return out;
}

CheckpointScore score_checkpoint(const std::vector<EvaluatedVehicle>& vehicles, const Checkpoint& c) {
  CheckpointScore s;
  s.checkpoint = c;
  for (int q = 0; q < kNumPredictors; ++q) {
    const std::vector<Outcome> o = outcomes_at(vehicles, c, static_cast<Predictor>(q));
    s.vehicles = static_cast<int>(o.size());
    if (o.empty()) continue;
    PredictorScore& ps = s.score[static_cast<std::size_t>(q)];
    for (const Outcome& x : o) {
      ps.accuracy += top_credit(x.p, x.possible, x.truth);
      ps.log_loss -= std::log(std::max(x.p[static_cast<std::size_t>(x.truth)], 1e-300));
    }
    ps.accuracy /= static_cast<double>(o.size());
    ps.log_loss /= static_cast<double>(o.size());
    ps.calibration_error = calibration_error(reliability_bins(o, 10));
  }
  return s;
}

namespace {

/// A scene of a site (an intersection built on it and the scene vehicles are added to).
struct SiteScene {
  std::unique_ptr<intersection::Intersection> x;
  std::unique_ptr<scene::Scene> scene;
};

/// A built site with its scene and, with lane routes, one scene per entry lane of each arm.
struct BuiltSite {
  maps::MapSite site;
  SiteScene main;
  std::array<std::vector<SiteScene>, 4> lane_scenes;  ///< [arm]
  std::array<std::vector<LaneScene>, 4> lanes;        ///< [arm]: the lane scenes with their entry poses
};

/// The intersection and scene of a site with the ego on `ego`; the ego's paths (which the filter
/// does not use) with the baseline's ratio 0 alone where the default critical ratios give none.
/// nullopt (noted) when even that fails.
std::optional<SiteScene> make_scene(std::shared_ptr<const intersection::SiteGeometry> site, intersection::Arm ego, const std::string& movement,
                                    IntentionEvaluation& e) {
  intersection::IntersectionSpec spec;
  spec.ego_approach = ego;
  spec.site = std::move(site);
  for (const bool fallback : {false, true}) {
    if (fallback) spec.paths.ratios = {0.0};
    try {
      SiteScene s;
      s.x = std::make_unique<intersection::Intersection>(spec);
      s.scene = std::make_unique<scene::Scene>(*s.x, scene::PathFamily::baseline);
      if (fallback) e.notes.push_back(fmt::format("movement {}: the ego's paths built with critical ratio 0 only", movement));
      return s;
    } catch (const Error& err) {
      if (fallback) e.notes.push_back(fmt::format("movement {}: no scene ({})", movement, err.what()));
    }
  }
  return std::nullopt;
}

std::optional<int> intention_of(maps::TurnKind kind) {
  switch (kind) {
    case maps::TurnKind::kLeft: return static_cast<int>(intersection::Intention::left);
    case maps::TurnKind::kStraight: return static_cast<int>(intersection::Intention::straight);
    case maps::TurnKind::kRight: return static_cast<int>(intersection::Intention::right);
    case maps::TurnKind::kUTurn: return std::nullopt;
  }
  return std::nullopt;
}

/// The movement per intention from approach `a` (the exit nearest the nominal turn of each kind).
std::array<std::optional<maps::Movement>, kIntentions> movements_of(const maps::Junction& junction, const maps::RoadEnd& a,
                                                                    const maps::JunctionParams& jp) {
  constexpr std::array<double, kIntentions> kNominal_rad{0.5 * std::numbers::pi, 0.0, -0.5 * std::numbers::pi};
  std::array<std::optional<maps::Movement>, kIntentions> chosen;
  for (const maps::RoadEnd& x : junction.exits) {
    const maps::Movement m = maps::make_movement(junction, a.index, x.index, jp);
    const std::optional<int> it = intention_of(m.kind);
    if (!it) continue;
    auto& c = chosen[static_cast<std::size_t>(*it)];
    const double nominal = kNominal_rad[static_cast<std::size_t>(*it)];
    if (!c || std::abs(m.turn_angle_rad - nominal) < std::abs(c->turn_angle_rad - nominal)) c = m;
  }
  return chosen;
}

/// One entry lane of an arm: every exit's route from that lane where the map's lanelets connect
/// them, else from the lane nearest it that does.
struct LaneRoutes {
  geometry::Pose2 entry;
  std::array<std::optional<geometry::Path>, kIntentions> routes;
};

/// The lanes of approach `a`: one per entry lane that some exit's route starts from.
std::vector<LaneRoutes> lane_routes_of(const maps::LaneletMap& map, const maps::Junction& junction, const maps::RoadEnd& a,
                                       const maps::JunctionParams& jp, const maps::StopLineIndex& stop_lines) {
  std::array<std::vector<maps::MapRoute>, kIntentions> by_kind;
  std::vector<geometry::Pose2> entries;
  const auto movements = movements_of(junction, a, jp);
  for (std::size_t k = 0; k < kIntentions; ++k) {
    if (!movements[k]) continue;
    for (const maps::MovementGeometry& g : maps::lane_geometries(map, junction, *movements[k], jp, stop_lines)) {
      maps::MapRoute r = maps::make_lane_route(map, *movements[k], g, 30.0);
      if (!r.path) continue;
      const bool known = std::any_of(entries.begin(), entries.end(), [&](const geometry::Pose2& e) { return (e.position - r.entry.position).norm() < 0.5; });
      if (!known) entries.push_back(r.entry);
      by_kind[k].push_back(std::move(r));
    }
  }
  std::vector<LaneRoutes> out;
  for (const geometry::Pose2& e : entries) {
    LaneRoutes l{e, {}};
    for (std::size_t k = 0; k < kIntentions; ++k) {
      double best_m = 1e300;
      for (const maps::MapRoute& r : by_kind[k]) {
        const double off_m = (r.entry.position - e.position).norm();
        if (off_m < best_m) {
          best_m = off_m;
          l.routes[k] = *r.path;
        }
      }
    }
    out.push_back(std::move(l));
  }
  return out;
}

intersection::Arm opposite(intersection::Arm a) { return static_cast<intersection::Arm>((static_cast<int>(a) + 2) % 4); }

/// Builds every left-turn movement's site (those that cannot be built are noted) and chooses, for
/// every approach, the site it is observed on: the first that holds it as its oncoming arm, else
/// the first that holds it at all.
/// With lane routes: one scene per entry lane of every arm but the ego's (noted where a lane's
/// scene cannot be built; an arm without lanes keeps the site's routes).
void build_lane_scenes(const maps::LaneletMap& map, const maps::MapTurns& all, const maps::JunctionParams& jp, BuiltSite& b,
                       IntentionEvaluation& e) {
  const maps::Junction* junction = nullptr;
  for (const maps::Junction& j : all.junctions) {
    if (j.index == b.site.junction) junction = &j;
  }
  if (junction == nullptr) throw Error("intention evaluation: the site's junction is not among the map's");
  const maps::StopLineIndex stop_lines(map);
  for (intersection::Arm arm : intersection::kArms) {
    const auto ai = static_cast<std::size_t>(arm);
    const std::string& name = b.site.site->arm_names[ai];
    if (name.empty() || arm == b.site.ego_arm) continue;
    for (const maps::RoadEnd& a : junction->approaches) {
      if (a.name != name) continue;
      for (const LaneRoutes& l : lane_routes_of(map, *junction, a, jp, stop_lines)) {
        auto site = std::make_shared<intersection::SiteGeometry>(*b.site.site);
        for (std::size_t k = 0; k < kIntentions; ++k) {
          if (site->routes[ai][k] && l.routes[k]) site->routes[ai][k] = *l.routes[k];
        }
        std::optional<SiteScene> s = make_scene(site, b.site.ego_arm, b.site.movement, e);
        if (!s) continue;
        b.lane_scenes[ai].push_back(std::move(*s));
        b.lanes[ai].push_back({b.lane_scenes[ai].back().scene.get(), l.entry});
      }
    }
  }
}

/// Builds every left-turn movement's site (those that cannot be built are noted) and chooses, for
/// every approach, the site it is observed on: the first that holds it as its oncoming arm, else
/// the first that holds it at all.
std::vector<BuiltSite> build_sites(const maps::LaneletMap& map, const maps::MapTurns& all, const maps::JunctionParams& jp,
                                   RouteSource routes, IntentionEvaluation& e,
                                   std::map<std::pair<int, std::string>, std::size_t>& chosen) {
  std::vector<BuiltSite> sites;
  for (const maps::MapTurn& t : all.turns) {
    BuiltSite b;
    try {
      b.site = maps::build_map_site(map, t.movement.name, jp);
    } catch (const Error& err) {
      e.notes.push_back(fmt::format("movement {}: no site ({})", t.movement.name, err.what()));
      continue;
    }
    std::optional<SiteScene> s = make_scene(b.site.site, b.site.ego_arm, t.movement.name, e);
    if (!s) continue;
    b.main = std::move(*s);
    if (routes == RouteSource::lane) build_lane_scenes(map, all, jp, b, e);
    sites.push_back(std::move(b));
  }
  for (int pass = 0; pass < 2; ++pass) {
    for (const BuiltSite& b : sites) {
      for (intersection::Arm arm : intersection::kArms) {
        const std::string& name = b.site.site->arm_names[static_cast<std::size_t>(arm)];
        if (name.empty() || arm == b.site.ego_arm) continue;
        const bool oncoming = arm == opposite(b.site.ego_arm);
        if (pass == 0 && !oncoming) continue;
        const auto key = std::make_pair(b.site.junction, name);
        if (chosen.count(key) != 0) continue;
        chosen[key] = e.approaches.size();
        ApproachSite a{b.site.junction, name, b.site.movement, arm, oncoming, 0, {}};
        const auto ai = static_cast<std::size_t>(arm);
        if (b.lanes[ai].empty()) {
          a.routes.push_back(b.site.site->routes[ai]);
        } else {
          for (const SiteScene& l : b.lane_scenes[ai]) a.routes.push_back(l.x->spec().site->routes[ai]);
        }
        e.approaches.push_back(std::move(a));
      }
    }
  }
  return sites;
}

const BuiltSite& site_of(const std::vector<BuiltSite>& sites, const ApproachSite& a) {
  for (const BuiltSite& b : sites) {
    if (b.site.movement == a.movement) return b;
  }
  throw Error("intention evaluation: no site for movement " + a.movement);
}

/// Observes one track through one junction, if an approach site holds it; records why not.
void evaluate_passage(const std::vector<BuiltSite>& sites, const maps::Junction& junction, const Track& track, std::size_t ti,
                      const std::map<std::pair<int, std::string>, std::size_t>& chosen, const leftturn::FilterParams& filter,
                      const IntentionEvalParams& params, const maps::JunctionParams& jp, IntentionEvaluation& e) {
  const auto passage = find_passage(track, junction, jp);
  if (!passage) return;
  const maps::Movement m = maps::make_movement(junction, passage->approach, passage->exit, jp);
  const std::string& approach = junction.approaches.at(static_cast<std::size_t>(passage->approach)).name;
  const auto it = chosen.find({junction.index, approach});
  const std::optional<int> truth = intention_of(m.kind);
  if (it == chosen.end()) {
    ++e.skipped["its approach is an arm of no left-turn movement's site"];
    return;
  }
  if (!truth) {
    ++e.skipped["a u-turn"];
    return;
  }
  ApproachSite& a = e.approaches[it->second];
  const BuiltSite& b = site_of(sites, a);
  EvaluatedVehicle v;
  v.track = ti;
  v.movement = a.movement;
  v.arm = a.arm;
  v.passage = m.name;
  v.truth = *truth;
  for (std::size_t k = 0; k < kIntentions; ++k) v.possible[k] = b.main.x->has_route(a.arm, intersection::kIntentions[k]);
  if (!v.possible[static_cast<std::size_t>(*truth)]) {
    ++e.skipped["its true exit has no route on the site"];
    return;
  }
  std::string why;
  auto snaps = observe_track(*b.main.scene, a.arm, track, passage->entry_sample, passage->exit_sample, filter, params, &why,
                             b.lanes[static_cast<std::size_t>(a.arm)]);
  if (!snaps) {
    ++e.skipped[why];
    return;
  }
  v.snapshots = std::move(*snaps);
  ++a.vehicles;
  e.vehicles.push_back(std::move(v));
}

/// The prior: per approach, the recorded frequencies of the exits (plus the pseudo count).
void fill_prior(IntentionEvaluation& e, const IntentionEvalParams& params) {
  std::map<std::pair<std::string, int>, IntentionProbs> counts;
  for (const EvaluatedVehicle& v : e.vehicles) counts[{v.movement, static_cast<int>(v.arm)}][static_cast<std::size_t>(v.truth)] += 1.0;
  for (EvaluatedVehicle& v : e.vehicles) {
    IntentionProbs p = counts[{v.movement, static_cast<int>(v.arm)}];
    for (std::size_t k = 0; k < kIntentions; ++k) p[k] = v.possible[k] ? p[k] + params.prior_pseudo_count : 0.0;
    floor_and_normalise(p, v.possible, 1e-300);
    for (IntentionSnapshot& s : v.snapshots) s.p[static_cast<std::size_t>(Predictor::prior)] = p;
  }
}

}  // namespace

IntentionEvaluation evaluate_intentions(const maps::LaneletMap& map, const std::vector<Track>& tracks,
                                        const leftturn::FilterParams& filter, const IntentionEvalParams& params,
                                        const maps::JunctionParams& junction) {
  const auto t0 = std::chrono::steady_clock::now();
  params.validate();
  filter.validate();
  junction.validate();
  IntentionEvaluation e;
  e.tracks = tracks.size();
  const maps::MapTurns all = maps::find_map_turns(map, junction, "map " + map.file);
  e.junctions = all.junctions;
  std::map<std::pair<int, std::string>, std::size_t> chosen;
  const std::vector<BuiltSite> sites = build_sites(map, all, junction, params.routes, e, chosen);
  for (std::size_t t = 0; t < tracks.size(); ++t) {
    if (tracks[t].samples.size() < 2) continue;
    for (const maps::Junction& j : all.junctions) evaluate_passage(sites, j, tracks[t], t, chosen, filter, params, junction, e);
  }
  fill_prior(e, params);
  for (const Checkpoint& c : default_checkpoints()) e.scores.push_back(score_checkpoint(e.vehicles, c));
  e.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return e;
}

}  // namespace ctp::interaction
