#include "ctp/eval/results.h"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <sstream>

#include "ctp/common/error.h"
#include "ctp/common/text_file.h"

namespace ctp::eval {

namespace {
constexpr const char* kHeader =
    "episode,scenario,planner,kind,oracle,seed,intersection,oncoming,intention,speed_mps,gap_m,behaviour,outcome,"
    "time_to_pass_s,duration_s,min_distance_m,min_ttc_s,too_close,path,hardest_braking_mps2,max_jerk_mps3,"
    "planning_mean_ms,planning_p99_ms,decisions,fallbacks";
constexpr std::size_t kColumns = 25;

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else if (c != '\r') {
      cur.push_back(c);
    }
  }
  out.push_back(cur);
  return out;
}

std::string opt(const std::optional<double>& v, int digits) {
  return v ? fmt::format("{:.{}f}", *v, digits) : std::string();
}
}  // namespace

std::string episodes_csv_header() { return kHeader; }

std::string to_csv(const EpisodeRow& r) {
  return fmt::format("{},{},{},{},{},{},{},{},{},{:.3f},{:.3f},{},{},{},{:.3f},{:.4f},{},{},{},{:.3f},{:.3f},{:.4f},{:.4f},{},{}",
                     r.episode, r.scenario, r.planner, r.kind, r.oracle ? 1 : 0, r.seed, r.intersection, r.oncoming,
                     r.intention, r.speed_mps, r.gap_m, r.behaviour, r.outcome, opt(r.time_to_pass_s, 3), r.duration_s,
                     r.min_distance_m, opt(r.min_ttc_s, 4), r.too_close ? 1 : 0, r.path, r.hardest_braking_mps2,
                     r.max_jerk_mps3, r.planning_mean_ms, r.planning_p99_ms, r.decisions, r.fallbacks);
}

EpisodeRow parse_episode_row(const std::string& line, const std::string& file, std::size_t line_no) {
  const std::vector<std::string> f = split(line);
  const std::string where = file + ":" + std::to_string(line_no);
  if (f.size() != kColumns) {
    throw InvalidInputError(fmt::format("{}: expected {} comma-separated fields, found {}", where, kColumns, f.size()));
  }
  static const std::vector<std::string> names = split(kHeader);
  auto num = [&](std::size_t k) -> double {
    double v = 0.0;
    const auto* b = f[k].data();
    const auto res = std::from_chars(b, b + f[k].size(), v);
    if (f[k].empty() || res.ec != std::errc() || res.ptr != b + f[k].size() || !std::isfinite(v) || v < 0.0) {
      throw InvalidInputError(where + ": " + names[k] + ": expected a finite number >= 0, found '" + f[k] + "'");
    }
    return v;
  };
  auto uint = [&](std::size_t k) -> std::uint64_t {
    std::uint64_t v = 0;
    const auto* b = f[k].data();
    const auto res = std::from_chars(b, b + f[k].size(), v);
    if (f[k].empty() || res.ec != std::errc() || res.ptr != b + f[k].size()) {
      throw InvalidInputError(where + ": " + names[k] + ": expected a non-negative integer, found '" + f[k] + "'");
    }
    return v;
  };
  auto optional = [&](std::size_t k) -> std::optional<double> {
    if (f[k].empty()) return std::nullopt;
    return num(k);
  };
  EpisodeRow r;
  r.episode = uint(0);
  r.scenario = uint(1);
  r.planner = f[2];
  r.kind = f[3];
  auto flag = [&](std::size_t k) -> bool {
    const std::uint64_t v = uint(k);
    if (v > 1) throw InvalidInputError(where + ": " + names[k] + ": expected 0 or 1, found '" + f[k] + "'");
    return v == 1;
  };
  r.oracle = flag(4);
  r.seed = uint(5);
  r.intersection = f[6];
  const std::uint64_t oncoming = uint(7);
  if (oncoming > 8) throw InvalidInputError(where + ": oncoming: expected 0 to 8, found '" + f[7] + "'");
  r.oncoming = static_cast<int>(oncoming);
  r.intention = f[8];
  r.speed_mps = num(9);
  r.gap_m = num(10);
  r.behaviour = f[11];
  r.outcome = f[12];
  if (r.outcome != "goal" && r.outcome != "collision" && r.outcome != "timeout") {
    throw InvalidInputError(where + ": outcome: expected goal, collision or timeout, found '" + r.outcome + "'");
  }
  r.time_to_pass_s = optional(13);
  r.duration_s = num(14);
  r.min_distance_m = num(15);
  r.min_ttc_s = optional(16);
  r.too_close = flag(17);
  r.path = f[18];
  r.hardest_braking_mps2 = num(19);
  r.max_jerk_mps3 = num(20);
  r.planning_mean_ms = num(21);
  r.planning_p99_ms = num(22);
  r.decisions = uint(23);
  const std::uint64_t fallbacks = uint(24);
  if (fallbacks > r.decisions) throw InvalidInputError(where + ": fallbacks: expected at most the decisions, found '" + f[24] + "'");
  r.fallbacks = static_cast<int>(fallbacks);
  return r;
}

std::vector<EpisodeRow> read_episodes(const std::string& path, bool* partial) {
  std::string text = read_text_file(path, "an episodes.csv file");
  bool cut = false;
  if (!text.empty() && text.back() != '\n') {
    const auto nl = text.rfind('\n');
    text = nl == std::string::npos ? std::string() : text.substr(0, nl + 1);
    cut = true;
  }
  if (partial) *partial = cut;
  std::vector<EpisodeRow> rows;
  std::istringstream lines(text);
  std::string line;
  std::size_t no = 0;
  while (std::getline(lines, line)) {
    ++no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (no == 1) {
      if (line != kHeader) throw InvalidInputError(path + ":1: expected the episodes.csv header '" + std::string(kHeader) + "'");
      continue;
    }
    if (line.empty()) continue;
    rows.push_back(parse_episode_row(line, path, no));
  }
  if (no == 0 && !cut) throw InvalidInputError(path + ": empty file, expected the episodes.csv header");
  return rows;
}

EpisodeRow make_row(const EpisodeSpec& e, const PlannerSpec& p, const sim::EpisodeResult& res) {
  EpisodeRow r;
  r.episode = e.index;
  r.scenario = e.scenario;
  r.planner = p.name;
  r.kind = std::string(to_string(p.kind));
  r.oracle = p.kind == AgentKind::pomdp && p.oracle;
  r.seed = e.seed;
  r.intersection = e.intersection;
  const sim::Scenario& s = e.scenario_def;
  r.oncoming = static_cast<int>(s.oncoming.size());
  if (!s.oncoming.empty()) {
    r.intention = std::string(ix::to_string(s.oncoming.front().intention));
    r.speed_mps = s.oncoming.front().speed_mps;
    r.gap_m = s.oncoming.front().distance_m;
  }
  r.behaviour = std::string(to_string(e.behaviour));
  r.outcome = std::string(sim::to_string(res.outcome));
  r.time_to_pass_s = res.time_to_pass_s;
  r.duration_s = res.duration_s;
  r.min_distance_m = std::min(res.min_distance_m, 1e3);
  if (res.min_ttc_s < 1e8) r.min_ttc_s = res.min_ttc_s;
  r.too_close = res.too_close;
  r.path = res.path_name;
  r.hardest_braking_mps2 = res.hardest_braking_mps2;
  r.max_jerk_mps3 = res.max_jerk_mps3;
  r.planning_mean_ms = res.planning_mean_ms;
  r.planning_p99_ms = res.planning_p99_ms;
  r.decisions = res.steps.size();
  r.fallbacks = res.fallbacks;
  return r;
}

EpisodeRow run_sweep_episode(const SweepSpec& sweep, std::size_t index) {
  return run_sweep_episode_traced(sweep, index).row;
}

SweepEpisodeRun run_sweep_episode_traced(const SweepSpec& sweep, std::size_t index) {
  SweepEpisodeRun run;
  run.spec = make_episode(sweep, index);
  const PlannerSpec& p = sweep.planners[run.spec.planner];
  std::unique_ptr<sim::Agent> agent = make_agent(p, run.spec.scenario_def);
  run.result = sim::run_episode(run.spec.scenario_def, *agent);
  run.row = make_row(run.spec, p, run.result);
  return run;
}

}  // namespace ctp::eval
