#include "ctp/replay/inserted.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>

namespace ctp::replay {

namespace {

std::optional<intersection::Intention> intention_of(maps::TurnKind k) {
  switch (k) {
    case maps::TurnKind::kLeft: return intersection::Intention::left;
    case maps::TurnKind::kStraight: return intersection::Intention::straight;
    case maps::TurnKind::kRight: return intersection::Intention::right;
    default: return std::nullopt;
  }
}

/// Whether passage `p` arrives on an arm of movement `m`'s site other than the ego's (the opposite
/// approach or a crossing one), with an exit the site has a route for: a vehicle the planner is
/// told of and yields to (ReplayWorld::perceive).
bool is_oncoming(const ReplayMovement& m, const JunctionPassage& p) {
  if (p.junction != m.turn.junction || p.approach < 0 || static_cast<std::size_t>(p.approach) >= m.arm_of_approach.size()) return false;
  const auto arm = m.arm_of_approach[static_cast<std::size_t>(p.approach)];
  const auto intention = intention_of(p.kind);
  if (!arm || *arm == m.site.ego_arm || !intention) return false;
  return m.site.site->routes[static_cast<std::size_t>(*arm)][static_cast<std::size_t>(*intention)].has_value();
}

/// The nearest present recorded vehicle of file `f` at `t_s` closer than the clearance to the
/// ego's start footprint, as a reason ("" when the start is clear).
std::string start_occupied(const Catalogue& c, std::size_t f, double t_s, const geometry::Footprint& ego, double clearance_m) {
  double nearest = 1e300;
  std::int64_t who = 0;
  for (std::size_t k : c.tracks_of_file[f]) {
    const RecordedVehicle& r = c.tracks[k].rec;
    if (!r.present_at(t_s)) continue;
    const geometry::Footprint fp = r.footprint(r.at_time(t_s));
    const double d = geometry::overlaps(ego, fp) ? 0.0 : geometry::distance(ego, fp);
    if (d < nearest) {
      nearest = d;
      who = c.tracks[k].track.track_id;
    }
  }
  if (nearest > 0.0 && nearest >= clearance_m) return "";
  return nearest <= 0.0 ? fmt::format("the ego's start overlaps recorded track {}", who)
                        : fmt::format("the ego's start is {:.2f} m from recorded track {} (clearance {:.2f} m)", nearest, who, clearance_m);
}

struct Candidate {
  std::size_t file = 0;
  double t_s = 0.0;
  std::vector<int> oncoming;
};

/// The candidate starts of movement `mi` over every file, in file and time order; the eligible
/// times whose start is occupied go to c.insertion_skipped.
std::vector<Candidate> candidates_of(Catalogue& c, std::size_t mi, const ReplayParams& params) {
  std::vector<Candidate> out;
  const geometry::Footprint ego = inserted_start_footprint(c.movements[mi], params);
  for (std::size_t f = 0; f < c.files.size(); ++f) {
    double t_begin = 1e300, t_end = -1e300;
    for (std::size_t k : c.tracks_of_file[f]) {
      t_begin = std::min(t_begin, c.tracks[k].rec.t_begin_s());
      t_end = std::max(t_end, c.tracks[k].rec.t_end_s());
    }
    for (long g = 0;; ++g) {
      const double t = t_begin + static_cast<double>(g) * params.inserted_spacing_s;
      if (t + params.inserted_oncoming_within_s > t_end + 1e-9) break;
      std::vector<int> oncoming = oncoming_at(c, mi, f, t, params);
      if (oncoming.empty()) continue;
      if (std::string why = start_occupied(c, f, t, ego, params.inserted_clearance_m); !why.empty()) {
        c.insertion_skipped.push_back({mi, f, t, std::move(why)});
        continue;
      }
      out.push_back({f, t, std::move(oncoming)});
    }
  }
  return out;
}

}  // namespace

geometry::Footprint inserted_start_footprint(const ReplayMovement& m, const ReplayParams& params, scene::VehicleSize size) {
  const geometry::Vec2 h = geometry::unit(m.turn.spec.start.heading_rad);
  return {m.turn.spec.start.position - h * params.start_distance_m, h, size.length_m, size.width_m};
}

std::vector<int> oncoming_at(const Catalogue& c, std::size_t mi, std::size_t f, double t_s, const ReplayParams& params) {
  const ReplayMovement& m = c.movements[mi];
  std::vector<int> ids;
  for (std::size_t k : c.tracks_of_file[f]) {
    for (const JunctionPassage& p : c.tracks[k].passages) {
      if (!is_oncoming(m, p) || p.exit_time_s < t_s || p.entry_time_s > t_s + params.inserted_oncoming_within_s) continue;
      ids.push_back(static_cast<int>(c.tracks[k].track.track_id));
      break;
    }
  }
  return ids;
}

void list_inserted_episodes(Catalogue& c, const ReplayParams& params) {
  c.inserted_candidates.assign(c.movements.size(), 0);
  if (params.inserted_per_movement <= 0) return;
  const auto n = static_cast<std::size_t>(params.inserted_per_movement);
  for (std::size_t mi = 0; mi < c.movements.size(); ++mi) {
    if (!c.movements[mi].refused.empty()) continue;
    std::vector<Candidate> cands = candidates_of(c, mi, params);
    const std::size_t total = cands.size();
    c.inserted_candidates[mi] = total;
    const std::size_t take = std::min(n, total);
    for (std::size_t i = 0; i < take; ++i) {
      // Spread evenly over the candidates (all of them when there are no more than n).
      Candidate& pick = cands[total <= n ? i : static_cast<std::size_t>(std::floor((static_cast<double>(i) + 0.5) * static_cast<double>(total) / static_cast<double>(n)))];
      ReplayEpisode e;
      e.index = c.episodes.size();
      e.kind = EpisodeKind::inserted;
      e.movement = mi;
      e.file = pick.file;
      e.oncoming = std::move(pick.oncoming);
      e.start_time_s = pick.t_s;
      e.start_speed_mps = params.inserted_speed_mps;
      e.start_s_m = -params.start_distance_m;
      c.episodes.push_back(std::move(e));
    }
  }
}

}  // namespace ctp::replay
