#include "ctp/replay/run.h"

#include <fmt/format.h>

#include <atomic>
#include <cmath>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "ctp/common/error.h"
#include "ctp/common/params_json.h"
#include "ctp/common/stats.h"
#include "ctp/common/text_file.h"
#include "ctp/eval/scenario.h"
#include "ctp/intersection/turn.h"

namespace ctp::replay {

namespace fs = std::filesystem;

std::vector<eval::PlannerSpec> named_planners(const std::string& comma_separated) {
  std::vector<eval::PlannerSpec> out;
  std::stringstream ss(comma_separated);
  std::string name;
  while (std::getline(ss, name, ',')) {
    eval::PlannerSpec p;
    p.name = name;
    if (name == "ours") {
    } else if (name == "baseline") {
      p.paths = scene::PathFamily::baseline;
    } else if (name == "gap_acceptance") {
      p.kind = eval::AgentKind::gap_acceptance;
    } else if (name == "cautious") {
      p.kind = eval::AgentKind::cautious;
    } else if (name == "oracle") {
      p.oracle = true;
    } else {
      throw InvalidInputError("--planners: unknown planner '" + name + "'; expected names from ours, baseline, gap_acceptance, cautious, oracle");
    }
    out.push_back(p);
  }
  if (out.empty()) throw InvalidInputError("--planners: expected at least one planner");
  return out;
}

namespace {

std::string opt(const std::optional<double>& v) { return v ? fmt::format("{:.3f}", *v) : ""; }

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::stringstream ss(line);
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

constexpr const char* kColumns[] = {"episode", "replay_episode", "episode_kind", "planner", "kind", "oracle", "seed", "movement", "file",
                                    "track_id", "start_time_s", "agents", "start_speed_mps", "outcome", "collision", "at_fault", "time_to_pass_s",
                                    "human_time_to_pass_s", "min_distance_m", "min_ttc_s", "too_close", "progress", "duration_s",
                                    "comfortable", "comfort_violation", "offroad_samples", "vehicles_replaced", "vehicles_not_held",
                                    "decisions", "planning_mean_ms", "planning_max_ms", "emergency_brakes", "stop_rule", "stopped",
                                    "stop_s", "stop_offset_m", "human_stopped", "human_stop_s", "turn_wait_s",
                                    "turns_given"};

/// "" (no stop required), 0 or 1.
std::string opt_flag(const std::optional<bool>& b) { return b ? (*b ? "1" : "0") : ""; }

}  // namespace

std::string replay_csv_header() {
  std::string h;
  for (const char* c : kColumns) {
    if (!h.empty()) h.push_back(',');
    h.append(c);
  }
  return h;
}

std::string to_csv(const ReplayRow& r) {
  const ReplayMetrics& m = r.metrics;
  return fmt::format("{},{},{},{},{},{},{},{},{},{},{:.3f},{},{:.3f},{},{},{},{},{},{},{},{},{:.4f},{:.2f},{},{},{},{},{},{},{:.3f},{:.3f},{},{},{},{:.2f},{},{},{:.2f},{:.2f},{}",
                     r.episode, r.replay_episode, name_of(r.episode_kind), r.planner, r.kind, r.oracle ? 1 : 0, r.seed, r.movement, r.file,
                     r.track_id ? std::to_string(*r.track_id) : std::string(), r.start_time_s, r.agents, r.start_speed_mps, name_of(m.outcome), name_of(m.collision), m.collision == CollisionKind::at_fault ? 1 : 0,
                     opt(m.time_to_pass_s), opt(r.human_time_to_pass_s), opt(m.min_distance_m), opt(m.min_ttc_s), m.too_close ? 1 : 0,
                     m.progress, m.duration_s, r.comfortable ? 1 : 0, r.comfort_violation, m.offroad_samples, r.vehicles_replaced,
                     r.vehicles_not_held, r.decisions, r.planning_mean_ms, r.planning_max_ms, r.emergency_brakes, r.stop_rule,
                     opt_flag(m.stopped), m.stop_s, opt(m.stop_offset_m), opt_flag(r.human_stopped), r.human_stop_s,
                     m.turn_wait_s, m.turns_given);
}

namespace {

struct Cells {
  const std::vector<std::string>& c;
  const std::string& file;
  std::size_t line;
  std::size_t k = 0;
  const std::string& next() { return c[k++]; }
  [[noreturn]] void fail(const std::string& what) const {
    throw InvalidInputError(fmt::format("{}:{}: {}: expected {}", file, line, kColumns[k - 1], what));
  }
  double number() {
    const std::string& s = next();
    try {
      std::size_t used = 0;
      const double v = std::stod(s, &used);
      if (used == s.size() && std::isfinite(v)) return v;
    } catch (const std::exception&) {
    }
    fail("a number, got '" + s + "'");
  }
  std::uint64_t integer() {
    const std::string& s = next();
    try {
      std::size_t used = 0;
      const std::uint64_t v = std::stoull(s, &used);
      if (used == s.size() && !s.empty() && s[0] != '-') return v;
    } catch (const std::exception&) {
    }
    fail("a whole number, got '" + s + "'");
  }
  std::optional<double> maybe() {
    if (c[k].empty()) {
      ++k;
      return std::nullopt;
    }
    return number();
  }
  std::optional<bool> flag() {
    const std::string& s = next();
    if (s.empty()) return std::nullopt;
    if (s == "0" || s == "1") return s == "1";
    fail("0, 1 or nothing, got '" + s + "'");
  }
  template <typename E>
  E named() {
    const std::string& s = next();
    for (const auto& nv : enum_names(E{})) {
      if (nv.name == s) return nv.value;
    }
    fail("a known name, got '" + s + "'");
  }
};

}  // namespace

ReplayRow parse_replay_row(const std::string& line, const std::string& file, std::size_t line_no) {
  const std::vector<std::string> c = split(line);
  if (c.size() != std::size(kColumns)) {
    throw InvalidInputError(fmt::format("{}:{}: expected {} fields, got {}", file, line_no, std::size(kColumns), c.size()));
  }
  Cells x{c, file, line_no};
  ReplayRow r;
  r.episode = x.integer();
  r.replay_episode = x.integer();
  r.episode_kind = x.named<EpisodeKind>();
  r.planner = x.next();
  r.kind = x.next();
  r.oracle = x.number() != 0.0;
  r.seed = x.integer();
  r.movement = x.next();
  r.file = x.next();
  if (const auto id = x.maybe()) r.track_id = static_cast<std::int64_t>(*id);
  r.start_time_s = x.number();
  r.agents = x.next();
  r.start_speed_mps = x.number();
  ReplayMetrics& m = r.metrics;
  m.outcome = x.named<sim::Outcome>();
  m.collision = x.named<CollisionKind>();
  x.next();  // at_fault: from collision
  m.time_to_pass_s = x.maybe();
  r.human_time_to_pass_s = x.maybe();
  m.min_distance_m = x.maybe();
  m.min_ttc_s = x.maybe();
  m.too_close = x.number() != 0.0;
  m.progress = x.number();
  m.duration_s = x.number();
  r.comfortable = x.number() != 0.0;
  r.comfort_violation = x.next();
  m.offroad_samples = static_cast<int>(x.number());
  r.vehicles_replaced = static_cast<int>(x.number());
  r.vehicles_not_held = static_cast<int>(x.number());
  r.decisions = static_cast<std::size_t>(x.number());
  r.planning_mean_ms = x.number();
  r.planning_max_ms = x.number();
  r.emergency_brakes = static_cast<int>(x.number());
  r.stop_rule = std::string(maps::to_string(x.named<maps::ApproachRule>()));
  m.stopped = x.flag();
  m.stop_s = x.number();
  m.stop_offset_m = x.maybe();
  r.human_stopped = x.flag();
  r.human_stop_s = x.number();
  m.turn_wait_s = x.number();
  m.turns_given = static_cast<int>(x.number());
  return r;
}

std::uint64_t episode_seed(std::uint64_t seed, std::size_t k) {
  std::uint64_t x = seed * 0x9E3779B97F4A7C15ULL + k * 0xBF58476D1CE4E5B9ULL + 1;
  x ^= x >> 31;
  return x;
}

bool same_result(const ReplayRow& a, const ReplayRow& b) {
  ReplayRow x = a, y = b;
  x.planning_mean_ms = y.planning_mean_ms = 0.0;
  x.planning_max_ms = y.planning_max_ms = 0.0;
  return to_csv(x) == to_csv(y);
}

namespace {

/// Adds row `r` (line `no`) to `f`: a repeat of an earlier row's result is counted once, another
/// result for the same episode refused.
void add_row(ReplayFile& f, ReplayRow r, std::size_t no, const std::string& path) {
  const auto [it, first] = f.line_of.try_emplace(r.episode, no);
  if (first) {
    f.rows.push_back(std::move(r));
    return;
  }
  const auto earlier = std::find_if(f.rows.begin(), f.rows.end(), [&](const ReplayRow& e) { return e.episode == r.episode; });
  if (!same_result(*earlier, r)) {
    throw InvalidInputError(fmt::format("{}:{}: episode {} has another result here ({}, {}) than on line {} ({}, {}); expected one "
                                        "result per episode (the file mixes two runs: keep one of them)",
                                        path, no, r.episode, name_of(r.metrics.outcome), name_of(r.metrics.collision), it->second,
                                        name_of(earlier->metrics.outcome), name_of(earlier->metrics.collision)));
  }
  ++f.duplicates;
}

}  // namespace

ReplayFile parse_replay_file(std::string_view text, const std::string& path) {
  ReplayFile f;
  const auto last_nl = text.rfind('\n');
  f.complete_bytes = last_nl == std::string_view::npos ? 0 : last_nl + 1;
  f.cut = f.complete_bytes < text.size();
  std::size_t no = 0;
  for (std::size_t pos = 0; pos < f.complete_bytes;) {
    const std::size_t eol = text.find('\n', pos);
    std::string line(text.substr(pos, eol - pos));
    pos = eol + 1;
    ++no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (no == 1) {
      if (line != replay_csv_header()) throw InvalidInputError(path + ":1: expected the header of a replay's episodes.csv");
      continue;
    }
    if (line.empty()) continue;
    add_row(f, parse_replay_row(line, path, no), no, path);
  }
  if (no == 0 && !f.cut) throw InvalidInputError(path + ": empty file, expected the header of a replay's episodes.csv");
  return f;
}

ReplayFile read_replay_file(const std::string& path) { return parse_replay_file(read_text_file(path, "a replay's episodes", kMaxEpisodesCsvBytes), path); }

std::vector<ReplayRow> read_replay_rows(const std::string& path, bool* partial) {
  ReplayFile f = read_replay_file(path);
  if (partial) *partial = f.cut;
  return std::move(f.rows);
}

namespace {

/// The planner's scenario for this episode (as eval::make_episode resolves a sweep's).
eval::Scenario episode_scenario(const ReplaySpec& spec, const ReplayEpisode& e, const eval::PlannerSpec& p, std::uint64_t seed) {
  const Catalogue& c = *spec.catalogue;
  eval::Scenario s = spec.base;
  const std::string file = fs::path(c.files[e.file]).filename().string();
  s.name = e.track ? fmt::format("replay {} track {}", file, c.tracks[*e.track].track.track_id)
                   : fmt::format("replay {} inserted at {:.1f} s", file, e.start_time_s);
  s.intersection = c.movements[e.movement].spec;
  s.ego.distance_m = -e.start_s_m;
  s.ego.speed_mps = e.start_speed_mps;
  s.planner.paths = p.kind == eval::AgentKind::pomdp ? p.paths : scene::PathFamily::ctp;
  s.planner.solver = p.solver;
  s.planner.oracle = p.kind == eval::AgentKind::pomdp && p.oracle;
  s.planner.told_within_m = p.kind == eval::AgentKind::pomdp ? p.told_within_m : std::nullopt;
  if (p.profile) leftturn::apply_profile(*p.profile, s.planner, s.intersection.paths);
  s.planner.seed = seed;
  s.planner.ego_size = s.ego.size;
  s.planner.precompute_lanes = false;
  s.seed = seed;
  return s;
}

}  // namespace

ReplayRow episode_identity(const ReplaySpec& spec, std::size_t index) {
  const Catalogue& c = *spec.catalogue;
  const std::size_t k = index / spec.planners.size();
  const eval::PlannerSpec& p = spec.planners[index % spec.planners.size()];
  const ReplayEpisode& e = c.episodes[k];
  ReplayRow r;
  r.episode = index;
  r.replay_episode = k;
  r.episode_kind = e.kind;
  r.planner = p.name;
  r.kind = std::string(eval::to_string(p.kind));
  r.oracle = p.kind == eval::AgentKind::pomdp && p.oracle;
  r.seed = episode_seed(spec.seed, k);
  r.movement = c.movements[e.movement].name;
  r.file = fs::path(c.files[e.file]).filename().string();
  if (e.track) r.track_id = c.tracks[*e.track].track.track_id;
  r.start_time_s = e.start_time_s;
  r.agents = std::string(name_of(spec.agents));
  r.start_speed_mps = e.start_speed_mps;
  r.human_time_to_pass_s = e.human_time_to_pass_s;
  r.stop_rule = std::string(maps::to_string(c.movements[e.movement].rule.rule));
  r.human_stopped = e.human_stopped;
  r.human_stop_s = e.human_stop_s;
  return r;
}

ReplayRow run_replay_episode(const ReplaySpec& spec, std::size_t index, std::vector<ReplayStep>* steps) {
  if (index >= spec.num_episodes()) {
    throw InvalidInputError(fmt::format("--episode {}: expected an index below {}", index, spec.num_episodes()));
  }
  const Catalogue& c = *spec.catalogue;
  const eval::PlannerSpec& p = spec.planners[index % spec.planners.size()];
  const ReplayEpisode& e = c.episodes[index / spec.planners.size()];
  ReplayRow r = episode_identity(spec, index);
  const eval::Scenario s = episode_scenario(spec, e, p, r.seed);
  const sim::EgoControl control = eval::ego_control(s.planner);
  const std::unique_ptr<scene::Agent> agent = eval::make_agent(p, s);
  ReplayWorld world(c, e, spec.agents, control.paths, s.ego.size, control.limits, spec.params);
  std::vector<double> times;
  while (world.outcome() == sim::Outcome::running) {
    const scene::Decision d = agent->decide(world.perceive());
    world.set_held(d.vehicle_ids);
    times.push_back(d.planning_ms);
    r.emergency_brakes += d.emergency_brake ? 1 : 0;
    r.vehicles_replaced += d.vehicles_replaced;
    r.vehicles_not_held += d.vehicles_not_held;
    if (steps) {
      ReplayStep st{world.time_s(), world.ego_position().x, world.ego_position().y, world.ego_heading_rad(), world.ego_s_m(), world.ego_v_mps(), d.accel_mps2, {}};
      for (const ReplayVehicle& v : world.vehicles()) {
        if (v.present) st.vehicles.push_back({v.id, v.state.position.x, v.state.position.y, v.state.heading_rad, v.state.speed_mps, v.perceived});
      }
      steps->push_back(std::move(st));
    }
    world.advance(d.accel_mps2, d.turn, d.path, control.decision_step_s, d.emergency_brake);
  }
  r.metrics = world.metrics();
  const sim::ComfortReport comfort = sim::comfort_report(world.ego_trajectory(), sim::World::kSample_s);
  r.comfortable = comfort.comfortable;
  r.comfort_violation = comfort.first_violation;
  r.decisions = times.size();
  if (!times.empty()) {
    double sum = 0.0;
    for (double x : times) sum += x;
    r.planning_mean_ms = sum / static_cast<double>(times.size());
    r.planning_max_ms = *std::max_element(times.begin(), times.end());
  }
  return r;
}

namespace {

/// The inserted episodes and the candidate starts skipped for an occupied start, per movement.
nlohmann::json inserted_json(const Catalogue& c) {
  nlohmann::json j = nlohmann::json::array();
  for (std::size_t mi = 0; mi < c.movements.size(); ++mi) {
    if (!c.movements[mi].refused.empty()) continue;
    nlohmann::json episodes = nlohmann::json::array(), skipped = nlohmann::json::array();
    for (const ReplayEpisode& e : c.episodes) {
      if (e.kind != EpisodeKind::inserted || e.movement != mi) continue;
      episodes.push_back({{"replay_episode", e.index}, {"file", fs::path(c.files[e.file]).filename().string()},
                          {"start_time_s", std::round(e.start_time_s * 1000.0) / 1000.0}, {"start_speed_mps", e.start_speed_mps},
                          {"oncoming", e.oncoming}});
    }
    for (const InsertionSkip& k : c.insertion_skipped) {
      if (k.movement != mi) continue;
      skipped.push_back({{"file", fs::path(c.files[k.file]).filename().string()}, {"start_time_s", std::round(k.time_s * 1000.0) / 1000.0},
                         {"reason", k.reason}});
    }
    const std::size_t candidates = mi < c.inserted_candidates.size() ? c.inserted_candidates[mi] : 0;
    if (episodes.empty() && skipped.empty() && candidates == 0) continue;
    j.push_back({{"movement", c.movements[mi].name}, {"candidates", candidates}, {"episodes", episodes}, {"skipped", skipped}});
  }
  return j;
}

}  // namespace

std::string replay_fingerprint(const ReplaySpec& spec) {
  nlohmann::json j;
  const Catalogue& c = *spec.catalogue;
  j["map"] = fs::path(c.map.file).filename().string();
  j["files"] = nlohmann::json::array();
  for (const std::string& f : c.files) j["files"].push_back(fs::path(f).filename().string());
  j["movements"] = nlohmann::json::array();
  for (const ReplayMovement& m : c.movements) j["movements"].push_back({{"name", m.name}, {"refused", m.refused}});
  j["agents"] = std::string(name_of(spec.agents));
  j["seed"] = spec.seed;
  j["episodes"] = spec.num_episodes();
  j["replay_episodes"] = c.episodes.size();
  j["params"] = params::params_json(spec.params);
  j["inserted"] = inserted_json(c);
  j["budget"] = {{"iterations", spec.base.budget.iterations}, {"time_ms", spec.base.budget.time_ms}};
  j["planners"] = nlohmann::json::array();
  for (const eval::PlannerSpec& p : spec.planners) {
    j["planners"].push_back({{"name", p.name}, {"kind", std::string(eval::to_string(p.kind))}, {"oracle", p.oracle},
                             {"paths", std::string(name_of(p.paths))}, {"rule", params::params_json(p.rule)},
                             {"profile", p.profile ? std::string(name_of(*p.profile)) : std::string("default")}});
  }
  j["planner"] = eval::to_json(spec.base)["planner"];
  return j.dump(1) + "\n";
}

std::string unclassified_csv(const Catalogue& c) {
  std::string out = "file,track_id,agent_type,movement,reason\n";
  for (const Unclassified& u : c.unclassified) {
    const TrackInfo& t = c.tracks[u.track];
    std::string reason = u.reason;
    std::replace(reason.begin(), reason.end(), ',', ';');
    out += fmt::format("{},{},{},{},{}\n", fs::path(c.files[t.file]).filename().string(), t.track.track_id, t.track.agent_type,
                       t.movement, reason);
  }
  return out;
}

}  // namespace ctp::replay
