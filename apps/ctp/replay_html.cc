#include "replay_html.h"

#include <algorithm>
#include <cmath>
#include <string_view>

#include "ctp/intersection/turn.h"
#include "ctp/leftturn/planner.h"
#include "output.h"

namespace ctp::app {

/// The viewer page (apps/ctp/replay/viewer.html), built into the tool by cmake/EmbedText.cmake.
extern const char kReplayViewerHtml[];

namespace {

using nlohmann::json;

/// Rounded to `decimals` places: the page draws to the centimetre and prints to the millimetre, and
/// shorter numbers keep a 40 s episode well under 2 MB.
double rounded(double v, int decimals) {
  const double k = std::pow(10.0, decimals);
  return std::round(v * k) / k;
}

json point_json(geometry::Vec2 p) { return json::array({rounded(p.x, 3), rounded(p.y, 3)}); }

/// The path from s0_m to s1_m as a flat [x0, y0, x1, y1, ...], a point every `spacing_m`.
json polyline_json(const geometry::Path& path, double s0_m, double s1_m, double spacing_m = 0.5) {
  json out = json::array();
  const int n = std::max(1, static_cast<int>(std::ceil((s1_m - s0_m) / spacing_m)));
  for (int k = 0; k <= n; ++k) {
    const geometry::Vec2 p = path.point_at(s0_m + (s1_m - s0_m) * k / n);
    out.push_back(rounded(p.x, 2));
    out.push_back(rounded(p.y, 2));
  }
  return out;
}

json road_json(const intersection::Intersection& x) {
  json surfaces = json::array();
  for (const auto& quad : x.road_surfaces()) {
    json q = json::array();
    for (const geometry::Vec2& p : quad) {
      q.push_back(rounded(p.x, 2));
      q.push_back(rounded(p.y, 2));
    }
    surfaces.push_back(q);
  }
  json markings = json::array();
  for (const intersection::Marking& m : x.markings()) {
    static constexpr std::string_view kKinds[] = {"centre_line", "lane_line", "stop_line", "edge"};
    markings.push_back({kKinds[static_cast<int>(m.kind)], rounded(m.a.x, 2), rounded(m.a.y, 2), rounded(m.b.x, 2), rounded(m.b.y, 2)});
  }
  return {{"surfaces", surfaces}, {"markings", markings}};
}

json zone_json(const intersection::TurnPaths& tp) {
  json polygon = json::array();
  for (const geometry::Vec2& p : tp.zone.polygon) polygon.push_back(point_json(p));
  json ctps = json::array();
  for (const intersection::Ctp& c : tp.ctps) ctps.push_back({{"name", intersection::ctp_path_name(c.index - 1)}, {"xy", point_json(c.position)}});
  return {{"L_m", rounded(tp.zone.L_m, 3)}, {"polygon", polygon}, {"ctps", ctps}, {"goal", point_json(tp.goal)}};
}

json ego_paths_json(const scene::Scene& scene, double from_s_m) {
  json out = json::array();
  for (const scene::EgoPath& p : scene.ego_paths()) {
    out.push_back({{"name", p.name},
                   {"xy", polyline_json(p.path, from_s_m, p.goal_s_m)},
                   {"turn_s_m", rounded(p.turn_s_m, 3)},
                   {"exit_s_m", rounded(p.exit_s_m, 3)},
                   {"goal_s_m", rounded(p.goal_s_m, 3)}});
  }
  return out;
}

/// Each oncoming vehicle: its size, its routes (one per possible intention) and, for each ego path
/// and intention, the planner's conflict regions as pieces of both paths.
json vehicles_json(const eval::Scenario& s, scene::Scene scene) {
  json out = json::array();
  for (std::size_t i = 0; i < s.oncoming.size(); ++i) {
    const sim::OncomingSpec& o = s.oncoming[i];
    const scene::OtherVehicle& v = scene.other(scene.add_vehicle(o.approach, o.lane, o.size));
    json routes = json::object();
    json conflicts = json::array();
    for (intersection::Intention it : intersection::kIntentions) {
      const auto k = static_cast<std::size_t>(it);
      if (!v.possible[k]) continue;
      routes[std::string(intersection::to_string(it))] = polyline_json(v.routes[k], -o.distance_m, v.routes[k].length_m());
      for (int p = 0; p < scene.num_paths(); ++p) {
        for (const intersection::ConflictRegion& c : v.conflicts[static_cast<std::size_t>(p)][k]) {
          conflicts.push_back({{"path", p},
                               {"intention", std::string(intersection::to_string(it))},
                               {"ego_s_m", {rounded(c.ego_s.begin_m, 2), rounded(c.ego_s.end_m, 2)}},
                               {"ego_xy", polyline_json(scene.ego_path(p).path, c.ego_s.begin_m, c.ego_s.end_m, 0.25)},
                               {"other_xy", polyline_json(v.routes[k], c.other_s.begin_m, c.other_s.end_m, 0.25)}});
        }
      }
    }
    out.push_back({{"id", i},
                   {"approach", std::string(intersection::to_string(o.approach))},
                   {"lane", o.lane},
                   {"length_m", o.size.length_m},
                   {"width_m", o.size.width_m},
                   {"routes", routes},
                   {"conflicts", conflicts}});
  }
  return out;
}

/// Headings are not in the step record: the ego's is its path's where the recorded position lies
/// on it (every candidate path shares the approach), another vehicle's its route's at the
/// projection of its position (the route of its intention at that step).
class Headings {
 public:
  Headings(const intersection::Intersection& x, const eval::Scenario& s, const scene::Scene& scene) : scene_(scene) {
    for (const sim::OncomingSpec& o : s.oncoming) {
      std::array<geometry::Path, 3> r;
      for (intersection::Intention it : intersection::kIntentions) {
        if (x.has_route(o.approach, it)) r[static_cast<std::size_t>(it)] = x.route_from(o.approach, o.lane, it).path;
      }
      routes_.push_back(std::move(r));
    }
    last_.assign(s.oncoming.size(), 0.0);
  }
  double ego(const sim::StepRecord& st) {
    for (const scene::EgoPath& p : scene_.ego_paths()) {
      if ((p.path.point_at(st.ego_s_m) - geometry::Vec2{st.ego_x_m, st.ego_y_m}).norm() < 1e-3) {
        ego_last_ = p.path.heading_at(st.ego_s_m);
        break;
      }
    }
    return ego_last_;
  }
  double other(std::size_t i, const sim::VehicleRecord& v) {
    const geometry::Path& route = routes_[i][static_cast<std::size_t>(v.intention)];
    if (!route.empty()) last_[i] = route.heading_at(route.to_frenet({v.x_m, v.y_m}).s_m);
    return last_[i];
  }

 private:
  const scene::Scene& scene_;
  std::vector<std::array<geometry::Path, 3>> routes_;
  std::vector<double> last_;
  double ego_last_ = 0.0;
};

json step_json(const sim::StepRecord& st, Headings& headings) {
  const scene::Decision& d = st.decision;
  json vehicles = json::array();
  for (std::size_t i = 0; i < st.vehicles.size(); ++i) {
    const sim::VehicleRecord& v = st.vehicles[i];
    vehicles.push_back({v.present ? 1 : 0, rounded(v.x_m, 3), rounded(v.y_m, 3), rounded(headings.other(i, v), 4), rounded(v.v_mps, 3),
                        static_cast<int>(v.intention), rounded(v.belief[0], 4), rounded(v.belief[1], 4), rounded(v.belief[2], 4)});
  }
  json root = json::array();
  for (const scene::RootActionValue& a : d.root_actions) root.push_back({a.accel_mps2, a.turn ? 1 : 0, a.visits, rounded(a.q, 2)});
  return {{"t", rounded(st.t_s, 3)},
          {"ego", {rounded(st.ego_x_m, 3), rounded(st.ego_y_m, 3), rounded(headings.ego(st), 4), rounded(st.ego_v_mps, 3), rounded(st.ego_s_m, 3)}},
          {"a", d.accel_mps2},
          {"turn", d.turn ? 1 : 0},
          {"path", d.path},
          {"search", {d.search_accel_mps2, d.search_turn ? 1 : 0}},
          {"fallback", d.fallback ? 1 : 0},
          {"shielded", d.shielded ? 1 : 0},
          {"safe_share", rounded(d.safe_share, 3)},
          {"iterations", d.iterations},
          {"planning_ms", rounded(d.planning_ms, 2)},
          {"vehicles", vehicles},
          {"root", root}};
}

json meta_json(const eval::Scenario& s, const sim::EpisodeResult& r) {
  const sim::EpisodeMetrics& m = r.metrics;
  const auto maybe = [](const std::optional<double>& v) { return v ? json(rounded(*v, 3)) : json(nullptr); };
  return {{"scenario", s.name},
          {"intersection", s.intersection.name},
          {"paths", std::string(name_of(s.planner.paths))},
          {"solver", std::string(name_of(s.planner.solver))},
          {"seed", s.seed},
          {"outcome", std::string(sim::to_string(m.outcome))},
          {"path", m.path_name},
          {"time_to_pass_s", maybe(m.time_to_pass_s)},
          {"duration_s", rounded(m.duration_s, 3)},
          {"min_distance_m", maybe(m.min_distance_m)},
          {"decision_step_s", s.planner.model.step_s},
          {"ego", {{"length_m", s.ego.size.length_m}, {"width_m", s.ego.size.width_m}}}};
}

}  // namespace

json replay_data(const eval::Scenario& s, const sim::EpisodeResult& r) {
  const intersection::Intersection x{s.intersection};
  // The planner's own scene: its paths, and its conflict regions (footprint clearance).
  leftturn::PlannerParams pp = eval::planner_params(s);
  pp.precompute_lanes = false;
  pp.reserve_history_steps = 0;
  const leftturn::Planner planner(x, pp);
  const scene::Scene& scene = planner.scene();
  json j;
  j["format"] = 1;
  j["meta"] = meta_json(s, r);
  j["road"] = road_json(x);
  j["zone"] = zone_json(x.ego_paths());
  j["ego_paths"] = ego_paths_json(scene, -std::max(5.0, s.ego.distance_m));
  j["vehicles"] = vehicles_json(s, scene);
  j["intentions"] = {"left", "straight", "right"};
  Headings headings(x, s, scene);
  json steps = json::array();
  for (const sim::StepRecord& st : r.steps) steps.push_back(step_json(st, headings));
  j["steps"] = steps;
  return j;
}

std::string replay_html(const nlohmann::json& data) {
  // Inside <script>, "</script>" or "<!--" in a string would end the script: '<' only occurs in
  // JSON strings, where \u003c means the same.
  std::string text = data.dump();
  std::string safe;
  safe.reserve(text.size());
  for (char c : text) {
    if (c == '<') {
      safe += "\\u003c";
    } else {
      safe += c;
    }
  }
  std::string page = kReplayViewerHtml;
  static constexpr std::string_view kSlot = "/*CTP_REPLAY_DATA*/null";
  const auto at = page.find(kSlot);
  if (at == std::string::npos) throw Error("replay viewer template: no data slot");
  page.replace(at, kSlot.size(), safe);
  return page;
}

void write_replay_html(const std::filesystem::path& dir, const eval::Scenario& s, const sim::EpisodeResult& r) {
  write_text(dir / "replay.html", replay_html(replay_data(s, r)));
}

}  // namespace ctp::app
