#include "ctp/eval/results.h"

#include <fmt/format.h>

#include <charconv>
#include <iterator>
#include <map>
#include <limits>
#include <cmath>
#include <sstream>

#include "ctp/common/error.h"
#include "ctp/common/text_file.h"

namespace ctp::eval {

std::vector<std::string> split_csv_row(const std::string& line) {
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

namespace {

std::string opt(const std::optional<double>& v, int digits) {
  return v ? fmt::format("{:.{}f}", *v, digits) : std::string();
}

/// One cell of a row being read, with what a message about it names.
struct Cell {
  const std::string& text;
  const std::string& where;  ///< file:line
  std::string_view column;

  [[noreturn]] void fail(const std::string& expected) const {
    throw InvalidInputError(where + ": " + std::string(column) + ": expected " + expected + ", found '" + text + "'");
  }
  double number() const {
    double v = 0.0;
    const auto res = std::from_chars(text.data(), text.data() + text.size(), v);
    if (text.empty() || res.ec != std::errc() || res.ptr != text.data() + text.size() || !std::isfinite(v) || v < 0.0) {
      fail("a finite number >= 0");
    }
    return v;
  }
  std::uint64_t count(std::uint64_t max = std::numeric_limits<std::uint64_t>::max()) const {
    std::uint64_t v = 0;
    const auto res = std::from_chars(text.data(), text.data() + text.size(), v);
    if (text.empty() || res.ec != std::errc() || res.ptr != text.data() + text.size()) fail("a non-negative integer");
    if (v > max) fail("at most " + std::to_string(max));
    return v;
  }
  bool flag() const { return count(1) == 1; }
  double any_number() const {
    double v = 0.0;
    const auto res = std::from_chars(text.data(), text.data() + text.size(), v);
    if (text.empty() || res.ec != std::errc() || res.ptr != text.data() + text.size() || !std::isfinite(v)) fail("a finite number");
    return v;
  }
  std::optional<double> maybe() const { return text.empty() ? std::nullopt : std::optional<double>(number()); }
};

const std::optional<sim::Avoidability>& avoid(const EpisodeRow& r) { return r.metrics.avoidability; }

/// The verdict a cell of an avoid_* column fills (null: the row has none, and the cell is empty).
sim::Avoidability* avoid_cell(EpisodeRow& r, const Cell& c) {
  if (!r.metrics.avoidability) {
    if (!c.text.empty()) c.fail("empty (the row has no avoidability verdict)");
    return nullptr;
  }
  if (c.text.empty()) c.fail("a value (the row has an avoidability verdict)");
  return &*r.metrics.avoidability;
}

/// A column of episodes.csv: its name, how a row writes it and how it is read back.
struct Column {
  std::string_view name;
  std::string (*write)(const EpisodeRow&);
  void (*read)(EpisodeRow&, const Cell&);
};

/// The column counting the decisions rule `O` of the safety layer changed.
template <scene::Override O>
constexpr Column override_column(std::string_view name) {
  constexpr auto k = static_cast<std::size_t>(O);
  return {name, [](const EpisodeRow& r) { return std::to_string(r.metrics.overrides[k]); },
          [](EpisodeRow& r, const Cell& c) { r.metrics.overrides[k] = static_cast<int>(c.count(100000)); }};
}

// The columns, in file order. The numbers' precision is part of the format (a resumed or merged
// sweep compares rows as text).
constexpr Column kColumns[] = {
    {"episode", [](const EpisodeRow& r) { return std::to_string(r.episode); }, [](EpisodeRow& r, const Cell& c) { r.episode = c.count(); }},
    {"scenario", [](const EpisodeRow& r) { return std::to_string(r.scenario); }, [](EpisodeRow& r, const Cell& c) { r.scenario = c.count(); }},
    {"planner", [](const EpisodeRow& r) { return r.planner; }, [](EpisodeRow& r, const Cell& c) { r.planner = c.text; }},
    {"kind", [](const EpisodeRow& r) { return r.kind; }, [](EpisodeRow& r, const Cell& c) { r.kind = c.text; }},
    {"oracle", [](const EpisodeRow& r) { return std::string(r.oracle ? "1" : "0"); }, [](EpisodeRow& r, const Cell& c) { r.oracle = c.flag(); }},
    {"seed", [](const EpisodeRow& r) { return std::to_string(r.seed); }, [](EpisodeRow& r, const Cell& c) { r.seed = c.count(); }},
    {"intersection", [](const EpisodeRow& r) { return r.intersection; }, [](EpisodeRow& r, const Cell& c) { r.intersection = c.text; }},
    {"oncoming", [](const EpisodeRow& r) { return std::to_string(r.oncoming); },
     [](EpisodeRow& r, const Cell& c) { r.oncoming = static_cast<int>(c.count(scene::kMaxOthers)); }},
    {"intention", [](const EpisodeRow& r) { return r.intention; }, [](EpisodeRow& r, const Cell& c) { r.intention = c.text; }},
    {"speed_mps", [](const EpisodeRow& r) { return fmt::format("{:.3f}", r.speed_mps); }, [](EpisodeRow& r, const Cell& c) { r.speed_mps = c.number(); }},
    {"gap_m", [](const EpisodeRow& r) { return fmt::format("{:.3f}", r.gap_m); }, [](EpisodeRow& r, const Cell& c) { r.gap_m = c.number(); }},
    {"behaviour", [](const EpisodeRow& r) { return r.behaviour; }, [](EpisodeRow& r, const Cell& c) { r.behaviour = c.text; }},
    {"outcome", [](const EpisodeRow& r) { return std::string(sim::to_string(r.metrics.outcome)); },
     [](EpisodeRow& r, const Cell& c) {
       const auto o = find_named<sim::Outcome>(c.text);
       if (!o || *o == sim::Outcome::running) c.fail("goal, collision or timeout");
       r.metrics.outcome = *o;
     }},
    {"time_to_pass_s", [](const EpisodeRow& r) { return opt(r.metrics.time_to_pass_s, 3); },
     [](EpisodeRow& r, const Cell& c) { r.metrics.time_to_pass_s = c.maybe(); }},
    {"duration_s", [](const EpisodeRow& r) { return fmt::format("{:.3f}", r.metrics.duration_s); },
     [](EpisodeRow& r, const Cell& c) { r.metrics.duration_s = c.number(); }},
    // Without another vehicle, and beyond 1 km, the distance is written as 1000 m.
    {"min_distance_m", [](const EpisodeRow& r) { return fmt::format("{:.4f}", std::min(r.metrics.min_distance_m.value_or(1e3), 1e3)); },
     [](EpisodeRow& r, const Cell& c) { r.metrics.min_distance_m = c.number(); }},
    {"min_ttc_s", [](const EpisodeRow& r) { return opt(r.metrics.min_ttc_s, 4); }, [](EpisodeRow& r, const Cell& c) { r.metrics.min_ttc_s = c.maybe(); }},
    {"too_close", [](const EpisodeRow& r) { return std::string(r.metrics.too_close ? "1" : "0"); },
     [](EpisodeRow& r, const Cell& c) { r.metrics.too_close = c.flag(); }},
    {"path", [](const EpisodeRow& r) { return r.metrics.path_name; }, [](EpisodeRow& r, const Cell& c) { r.metrics.path_name = c.text; }},
    {"comfortable", [](const EpisodeRow& r) { return std::string(r.metrics.comfort.comfortable ? "1" : "0"); },
     [](EpisodeRow& r, const Cell& c) { r.metrics.comfort.comfortable = c.flag(); }},
    {"comfort_violation", [](const EpisodeRow& r) { return r.metrics.comfort.first_violation; },
     [](EpisodeRow& r, const Cell& c) { r.metrics.comfort.first_violation = c.text; }},
    {"lon_accel_min_mps2", [](const EpisodeRow& r) { return fmt::format("{:.3f}", r.metrics.comfort.min_lon_accel_mps2); },
     [](EpisodeRow& r, const Cell& c) { r.metrics.comfort.min_lon_accel_mps2 = c.any_number(); }},
    {"lon_accel_max_mps2", [](const EpisodeRow& r) { return fmt::format("{:.3f}", r.metrics.comfort.max_lon_accel_mps2); },
     [](EpisodeRow& r, const Cell& c) { r.metrics.comfort.max_lon_accel_mps2 = c.any_number(); }},
    {"lat_accel_max_mps2", [](const EpisodeRow& r) { return fmt::format("{:.3f}", r.metrics.comfort.max_abs_lat_accel_mps2); },
     [](EpisodeRow& r, const Cell& c) { r.metrics.comfort.max_abs_lat_accel_mps2 = c.number(); }},
    {"lon_jerk_max_mps3", [](const EpisodeRow& r) { return fmt::format("{:.3f}", r.metrics.comfort.max_abs_lon_jerk_mps3); },
     [](EpisodeRow& r, const Cell& c) { r.metrics.comfort.max_abs_lon_jerk_mps3 = c.number(); }},
    {"jerk_max_mps3", [](const EpisodeRow& r) { return fmt::format("{:.3f}", r.metrics.comfort.max_abs_jerk_mps3); },
     [](EpisodeRow& r, const Cell& c) { r.metrics.comfort.max_abs_jerk_mps3 = c.number(); }},
    {"yaw_rate_max_rps", [](const EpisodeRow& r) { return fmt::format("{:.3f}", r.metrics.comfort.max_abs_yaw_rate_rps); },
     [](EpisodeRow& r, const Cell& c) { r.metrics.comfort.max_abs_yaw_rate_rps = c.number(); }},
    {"yaw_accel_max_rps2", [](const EpisodeRow& r) { return fmt::format("{:.3f}", r.metrics.comfort.max_abs_yaw_accel_rps2); },
     [](EpisodeRow& r, const Cell& c) { r.metrics.comfort.max_abs_yaw_accel_rps2 = c.number(); }},
    {"emergency_brakes", [](const EpisodeRow& r) { return std::to_string(r.metrics.emergency_brakes); },
     [](EpisodeRow& r, const Cell& c) { r.metrics.emergency_brakes = static_cast<int>(c.count(100000)); }},
    override_column<scene::Override::unsafe>("overrides_unsafe"),
    override_column<scene::Override::keep_options>("overrides_keep_options"),
    override_column<scene::Override::clear_region>("overrides_clear_region"),
    override_column<scene::Override::emergency>("overrides_emergency"),
    override_column<scene::Override::best_share>("overrides_best_share"),
    override_column<scene::Override::fallback>("overrides_fallback"),
    {"planning_mean_ms", [](const EpisodeRow& r) { return fmt::format("{:.4f}", r.metrics.planning_mean_ms); },
     [](EpisodeRow& r, const Cell& c) { r.metrics.planning_mean_ms = c.number(); }},
    {"planning_p99_ms", [](const EpisodeRow& r) { return fmt::format("{:.4f}", r.metrics.planning_p99_ms); },
     [](EpisodeRow& r, const Cell& c) { r.metrics.planning_p99_ms = c.number(); }},
    {"decisions", [](const EpisodeRow& r) { return std::to_string(r.metrics.decisions); },
     [](EpisodeRow& r, const Cell& c) { r.metrics.decisions = c.count(); }},
    {"fallbacks", [](const EpisodeRow& r) { return std::to_string(r.metrics.fallbacks); },
     [](EpisodeRow& r, const Cell& c) {
       if (c.count() > r.metrics.decisions) c.fail("at most the decisions");
       r.metrics.fallbacks = static_cast<int>(c.count());
     }},
    // The avoidability check of the collision, or else of coming too close (empty: neither).
    {"avoidable", [](const EpisodeRow& r) { return avoid(r) ? std::string(avoid(r)->avoidable ? "1" : "0") : std::string(); },
     [](EpisodeRow& r, const Cell& c) {
       if (c.text.empty()) return;
       r.metrics.avoidability.emplace();
       r.metrics.avoidability->avoidable = c.flag();
     }},
    {"avoid_vehicle", [](const EpisodeRow& r) { return avoid(r) ? std::to_string(avoid(r)->vehicle_id) : std::string(); },
     [](EpisodeRow& r, const Cell& c) {
       if (auto* a = avoid_cell(r, c)) a->vehicle_id = static_cast<int>(c.count(scene::kMaxOthers));
     }},
    {"avoid_visible_s", [](const EpisodeRow& r) { return avoid(r) ? fmt::format("{:.3f}", avoid(r)->visible_s) : std::string(); },
     [](EpisodeRow& r, const Cell& c) {
       if (auto* a = avoid_cell(r, c)) a->visible_s = c.number();
     }},
    {"avoid_event_s", [](const EpisodeRow& r) { return avoid(r) ? fmt::format("{:.3f}", avoid(r)->event_s) : std::string(); },
     [](EpisodeRow& r, const Cell& c) {
       if (auto* a = avoid_cell(r, c)) a->event_s = c.number();
     }},
    {"avoid_margin_m", [](const EpisodeRow& r) { return avoid(r) ? fmt::format("{:.4f}", avoid(r)->best_margin_m) : std::string(); },
     [](EpisodeRow& r, const Cell& c) {
       if (auto* a = avoid_cell(r, c)) a->best_margin_m = c.number();
     }},
    {"avoid_motion", [](const EpisodeRow& r) { return avoid(r) ? avoid(r)->motion : std::string(); },
     [](EpisodeRow& r, const Cell& c) {
       if (!r.metrics.avoidability) {
         if (!c.text.empty()) c.fail("empty (the row has no avoidability verdict)");
         return;
       }
       r.metrics.avoidability->motion = c.text;
     }},
    {"avoid_motions", [](const EpisodeRow& r) { return avoid(r) ? std::to_string(avoid(r)->motions) : std::string(); },
     [](EpisodeRow& r, const Cell& c) {
       if (auto* a = avoid_cell(r, c)) a->motions = static_cast<int>(c.count(100000000));
     }},
};
constexpr std::size_t kNumColumns = std::size(kColumns);

}  // namespace

std::string episodes_csv_header() {
  std::string h;
  for (const Column& c : kColumns) {
    if (!h.empty()) h += ',';
    h += c.name;
  }
  return h;
}

std::string to_csv(const EpisodeRow& r) {
  std::string line;
  for (const Column& c : kColumns) {
    if (!line.empty()) line += ',';
    line += c.write(r);
  }
  return line;
}

EpisodeRow parse_episode_row(const std::string& line, const std::string& file, std::size_t line_no) {
  const std::vector<std::string> f = split_csv_row(line);
  const std::string where = file + ":" + std::to_string(line_no);
  if (f.size() != kNumColumns) {
    throw InvalidInputError(fmt::format("{}: expected {} comma-separated fields, found {}", where, kNumColumns, f.size()));
  }
  EpisodeRow r;
  for (std::size_t k = 0; k < kNumColumns; ++k) kColumns[k].read(r, Cell{f[k], where, kColumns[k].name});
  return r;
}

bool same_result(const EpisodeRow& a, const EpisodeRow& b) {
  EpisodeRow x = a, y = b;
  x.metrics.planning_mean_ms = y.metrics.planning_mean_ms = 0.0;
  x.metrics.planning_p99_ms = y.metrics.planning_p99_ms = 0.0;
  return to_csv(x) == to_csv(y);
}

EpisodesFile parse_episodes(std::string_view text, const std::string& path) {
  EpisodesFile f;
  const auto last_nl = text.rfind('\n');
  f.complete_bytes = last_nl == std::string_view::npos ? 0 : last_nl + 1;
  f.cut = f.complete_bytes < text.size();
  std::map<std::size_t, std::size_t> line_of;  // episode -> its line
  std::size_t no = 0;
  for (std::size_t pos = 0; pos < f.complete_bytes;) {
    const std::size_t eol = text.find('\n', pos);
    std::string line(text.substr(pos, eol - pos));
    pos = eol + 1;
    ++no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (no == 1) {
      if (line != episodes_csv_header()) throw InvalidInputError(path + ":1: expected the episodes.csv header '" + episodes_csv_header() + "'");
      continue;
    }
    if (line.empty()) continue;
    EpisodeRow r = parse_episode_row(line, path, no);
    const auto [it, first] = line_of.try_emplace(r.episode, no);
    if (!first) {
      const EpisodeRow& earlier = f.rows[f.index_of.at(r.episode)];
      if (!same_result(earlier, r)) {
        throw InvalidInputError(fmt::format("{}:{}: episode {} has another result here ({}, {}) than on line {} ({}, {}); expected one "
                                            "result per episode (the file mixes two runs: keep one of them)",
                                            path, no, r.episode, sim::to_string(r.metrics.outcome), r.metrics.path_name, it->second,
                                            sim::to_string(earlier.metrics.outcome), earlier.metrics.path_name));
      }
      ++f.duplicates;
      continue;
    }
    f.index_of.emplace(r.episode, f.rows.size());
    f.rows.push_back(std::move(r));
    f.lines.push_back(no);
  }
  if (no == 0 && !f.cut) throw InvalidInputError(path + ": empty file, expected the episodes.csv header");
  return f;
}

EpisodesFile read_episodes_file(const std::string& path) {
  return parse_episodes(read_text_file(path, "an episodes.csv file", kMaxEpisodesCsvBytes), path);
}

std::vector<EpisodeRow> read_episodes(const std::string& path, bool* partial) {
  EpisodesFile f = read_episodes_file(path);
  if (partial) *partial = f.cut;
  return std::move(f.rows);
}

EpisodeRow make_row(const EpisodeSpec& e, const PlannerSpec& p, const sim::EpisodeResult& res) {
  EpisodeRow r;
  r.episode = e.index;
  r.scenario = e.scenario;
  r.planner = p.name;
  r.kind = std::string(name_of(p.kind));
  r.oracle = p.kind == AgentKind::pomdp && p.oracle;
  r.seed = e.seed;
  r.intersection = e.intersection;
  const sim::Scenario& s = e.scenario_def;
  r.oncoming = static_cast<int>(s.oncoming.size());
  if (!s.oncoming.empty()) {
    r.intention = std::string(intersection::to_string(s.oncoming.front().intention));
    r.speed_mps = s.oncoming.front().speed_mps;
    r.gap_m = s.oncoming.front().distance_m;
  }
  r.behaviour = std::string(name_of(e.behaviour));
  r.metrics = res.metrics;
  return r;
}

EpisodeRow run_sweep_episode(const SweepSpec& sweep, std::size_t index) {
  return run_sweep_episode_traced(sweep, index).row;
}

SweepEpisodeRun run_sweep_episode_traced(const SweepSpec& sweep, std::size_t index) {
  SweepEpisodeRun run;
  run.spec = make_episode(sweep, index);
  const PlannerSpec& p = sweep.planners[run.spec.planner];
  std::unique_ptr<scene::Agent> agent = make_agent(p, run.spec.scenario_def);
  run.result = run_scenario(run.spec.scenario_def, *agent);
  run.row = make_row(run.spec, p, run.result);
  return run;
}

}  // namespace ctp::eval
