// Whole runs: a scenario's closed-loop episode (as `ctp simulate`) with every step, and sweeps
// (as `ctp sweep`) with their rows, which carry the same names as episodes.csv. Runs release the GIL.
// `ctp replay` (recorded traffic) belongs here too, beside run_scenario and Sweep, once it exists.

#include <pybind11/stl.h>

#include <charconv>

#include "bindings.h"
#include "ctp/common/error.h"
#include "ctp/eval/results.h"
#include "ctp/eval/runner.h"
#include "ctp/eval/scenario.h"
#include "ctp/intersection/turn.h"
#include "ctp/io/scenario_file.h"
#include "ctp/io/sweep_file.h"

namespace ctp::python {

namespace {

/// An episode's record: its metrics (the names of summary.json), its steps as columns (the names
/// of steps.csv) and each step's full decision.
struct Episode {
  py::dict metrics;
  py::dict steps;
  std::vector<scene::Decision> decisions;
  int path = -1;
};

py::dict metrics_dict(const sim::EpisodeResult& r) {
  const sim::EpisodeMetrics& m = r.metrics;
  const auto maybe = [](const std::optional<double>& v) { return v ? py::object(py::float_(*v)) : py::object(py::none()); };
  py::dict d;
  d["outcome"] = std::string(sim::to_string(m.outcome));
  d["time_to_pass_s"] = maybe(m.time_to_pass_s);
  d["duration_s"] = m.duration_s;
  d["min_distance_m"] = maybe(m.min_distance_m);
  d["min_ttc_s"] = maybe(m.min_ttc_s);
  d["closer_than_safe_distance"] = m.too_close;
  d["path"] = m.path_name;
  const sim::ComfortReport& c = m.comfort;  // nuPlan's measures of the ego's motion (sim/comfort.h)
  d["comfortable"] = c.comfortable;
  d["comfort_violation"] = c.first_violation;
  sim::for_each_worst(c, [&](const char* name, double value) { d[name] = value; });
  d["emergency_brakes"] = m.emergency_brakes;
  d["max_lateral_accel_mps2"] = r.max_lateral_accel_mps2;
  d["planning_mean_ms"] = m.planning_mean_ms;
  d["planning_p99_ms"] = m.planning_p99_ms;
  d["planning_max_ms"] = r.planning_max_ms;
  d["decisions"] = m.decisions;
  d["fallbacks"] = m.fallbacks;
  return d;
}

template <class F>
py::array_t<double> column(const std::vector<sim::StepRecord>& steps, F&& f) {
  py::array_t<double> a(static_cast<py::ssize_t>(steps.size()));
  auto r = a.mutable_unchecked<1>();
  for (std::size_t i = 0; i < steps.size(); ++i) r(static_cast<py::ssize_t>(i)) = f(steps[i]);
  return a;
}

py::dict steps_dict(const std::vector<sim::StepRecord>& steps, std::size_t vehicles) {
  py::dict d;
  d["t_s"] = column(steps, [](const auto& s) { return s.t_s; });
  d["ego_x_m"] = column(steps, [](const auto& s) { return s.ego_x_m; });
  d["ego_y_m"] = column(steps, [](const auto& s) { return s.ego_y_m; });
  d["ego_s_m"] = column(steps, [](const auto& s) { return s.ego_s_m; });
  d["ego_v_mps"] = column(steps, [](const auto& s) { return s.ego_v_mps; });
  d["ego_a_mps2"] = column(steps, [](const auto& s) { return s.decision.accel_mps2; });
  d["turn"] = column(steps, [](const auto& s) { return s.decision.turn ? 1.0 : 0.0; });
  d["path"] = column(steps, [](const auto& s) { return static_cast<double>(s.decision.path); });
  d["march_ratio"] = column(steps, [](const auto& s) { return s.march_ratio; });
  d["planning_ms"] = column(steps, [](const auto& s) { return s.decision.planning_ms; });
  d["iterations"] = column(steps, [](const auto& s) { return static_cast<double>(s.decision.iterations); });
  d["fallback"] = column(steps, [](const auto& s) { return s.decision.fallback ? 1.0 : 0.0; });
  d["shielded"] = column(steps, [](const auto& s) { return s.decision.shielded ? 1.0 : 0.0; });
  d["safe_share"] = column(steps, [](const auto& s) { return s.decision.safe_share; });
  for (std::size_t i = 0; i < vehicles; ++i) {
    const auto v = [i](const sim::StepRecord& s) -> const sim::VehicleRecord& { return s.vehicles[i]; };
    const std::string o = "o" + std::to_string(i) + "_";
    d[py::str(o + "present")] = column(steps, [&](const auto& s) { return v(s).present ? 1.0 : 0.0; });
    d[py::str(o + "x_m")] = column(steps, [&](const auto& s) { return v(s).x_m; });
    d[py::str(o + "y_m")] = column(steps, [&](const auto& s) { return v(s).y_m; });
    d[py::str(o + "v_mps")] = column(steps, [&](const auto& s) { return v(s).v_mps; });
    py::list intention;
    for (const auto& s : steps) intention.append(name(v(s).intention));
    d[py::str(o + "intention")] = intention;
    static constexpr const char* kP[] = {"p_left", "p_straight", "p_right"};
    for (std::size_t k = 0; k < 3; ++k) d[py::str(o + kP[k])] = column(steps, [&](const auto& s) { return v(s).belief[k]; });
  }
  return d;
}

Episode make_episode(const sim::EpisodeResult& r, std::size_t vehicles) {
  Episode e;
  e.metrics = metrics_dict(r);
  e.steps = steps_dict(r.steps, vehicles);
  for (const sim::StepRecord& s : r.steps) e.decisions.push_back(s.decision);
  e.path = r.path;
  return e;
}

/// A value of an episodes.csv cell: int, float, None (empty) or str.
py::object cell(const std::string& text) {
  if (text.empty()) return py::none();
  std::int64_t i = 0;
  const char* end = text.data() + text.size();
  if (auto [p, ec] = std::from_chars(text.data(), end, i); ec == std::errc{} && p == end) return py::int_(i);
  double x = 0.0;
  if (auto [p, ec] = std::from_chars(text.data(), end, x); ec == std::errc{} && p == end) return py::float_(x);
  return py::str(text);
}

std::vector<std::string> split_commas(const std::string& line) {
  std::vector<std::string> out(1);
  for (char c : line) {
    if (c == ',') {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  return out;
}

py::dict row_dict(const eval::EpisodeRow& r) {
  static const std::vector<std::string> names = split_commas(eval::episodes_csv_header());
  const std::vector<std::string> cells = split_commas(eval::to_csv(r));
  py::dict d;
  for (std::size_t k = 0; k < names.size() && k < cells.size(); ++k) d[py::str(names[k])] = cell(cells[k]);
  return d;
}

py::list rows_list(const std::vector<eval::EpisodeRow>& rows) {
  py::list out;
  for (const eval::EpisodeRow& r : rows) out.append(row_dict(r));
  return out;
}

pomdp::Budget budget_of(std::optional<std::uint64_t> iterations, std::optional<double> time_ms, const pomdp::Budget& fallback) {
  if (!iterations && !time_ms) return fallback;
  pomdp::Budget b{iterations.value_or(0), time_ms.value_or(0.0)};
  b.validate("budget");
  return b;
}

Episode run_scenario(eval::Scenario s, std::optional<std::uint64_t> seed, std::optional<std::uint64_t> iterations, std::optional<double> time_ms) {
  if (seed) s.seed = *seed;
  s.budget = budget_of(iterations, time_ms, s.budget);
  sim::EpisodeResult r;
  {
    py::gil_scoped_release free;
    r = eval::run_scenario(s);
  }
  return make_episode(r, s.oncoming.size());
}

eval::Scenario scenario_from_dict(const py::object& d, const std::string& base_dir) {
  const std::string text = py::module_::import("json").attr("dumps")(d).cast<std::string>();
  return io::parse_scenario(io::YamlValue::load_string(text, "scenario"), base_dir);
}

void bind_scenario(py::module_& m) {
  py::class_<eval::Scenario>(m, "Scenario", "A scenario file: the world of an episode and the planner that drives the ego in it.")
      .def_property_readonly("name", [](const eval::Scenario& s) { return s.name; })
      .def_readwrite("seed", &eval::Scenario::seed)
      .def_property_readonly("intersection", [](const eval::Scenario& s) { return intersection::Intersection(s.intersection); })
      .def_property_readonly("budget", [](const eval::Scenario& s) { return py::make_tuple(s.budget.iterations, s.budget.time_ms); },
                             "(iterations, time_ms) per decision")
      .def("set_budget", [](eval::Scenario& s, std::uint64_t iterations, double time_ms) { s.budget = budget_of(iterations, time_ms, s.budget); },
           py::arg("iterations") = 0, py::arg("time_ms") = 0.0, "The budget per decision (0: no limit of that kind; one must be set).")
      .def("to_dict", [](const eval::Scenario& s) { return json_to_python(eval::to_json(s)); }, "Every parameter, resolved (as summary.json's).");
  m.def("load_scenario", &io::load_scenario_file, py::arg("path"), "Reads a scenario file (YAML, docs/scenarios.md).");
  m.def("scenario_from_dict", &scenario_from_dict, py::arg("scenario"), py::arg("base_dir") = ".",
        "A scenario from a dict in the scenario files' format; base_dir resolves relative file names.");

  py::class_<Episode>(m, "Episode", "A closed-loop episode: metrics (summary.json's names), steps (steps.csv's columns) and decisions.")
      .def_readonly("metrics", &Episode::metrics)
      .def_readonly("steps", &Episode::steps, "dict of columns: numpy arrays (o<i>_intention: a list of names); path: index into the paths")
      .def_readonly("decisions", &Episode::decisions, "each step's Decision, root actions included")
      .def_readonly("path", &Episode::path, "index of the path taken (-1: none)");
  m.def("run_scenario", &run_scenario, py::arg("scenario"), py::arg("seed") = py::none(), py::arg("iterations") = py::none(),
        py::arg("time_ms") = py::none(), "Runs the scenario's episode (as ctp simulate), optionally with another seed or budget.");
}

void bind_sweep(py::module_& m) {
  py::class_<eval::SweepSpec>(m, "Sweep", "A sweep file: planners compared over a space of scenarios (docs/evaluation.md).")
      .def_readonly("name", &eval::SweepSpec::name)
      .def_readonly("seed", &eval::SweepSpec::seed)
      .def_property_readonly("num_scenarios", &eval::SweepSpec::num_scenarios)
      .def_property_readonly("num_episodes", &eval::SweepSpec::num_episodes)
      .def_property_readonly("planners", [](const eval::SweepSpec& s) {
        std::vector<std::string> names;
        for (const auto& p : s.planners) names.push_back(p.name);
        return names;
      })
      .def("set_budget", [](eval::SweepSpec& s, std::uint64_t iterations, double time_ms) { s.base.budget = budget_of(iterations, time_ms, s.base.budget); },
           py::arg("iterations") = 0, py::arg("time_ms") = 0.0)
      .def("run_episode", [](const eval::SweepSpec& s, std::size_t k) {
             eval::SweepEpisodeRun run;
             {
               py::gil_scoped_release free;
               run = eval::run_sweep_episode_traced(s, k);
             }
             return py::make_tuple(row_dict(run.row), make_episode(run.result, run.spec.scenario_def.oncoming.size()));
           }, py::arg("episode"), "Runs episode k alone (as ctp sweep --episode K): (row, Episode).")
      .def("run", [](const eval::SweepSpec& s, const std::string& out_dir, int jobs, std::size_t shard, std::size_t shards) {
             eval::RunOptions o;
             o.out_dir = out_dir;
             o.jobs = jobs;
             o.shard = shard;
             o.shards = shards;
             {
               py::gil_scoped_release free;
               eval::run_sweep(s, o);
             }
             return rows_list(eval::read_episodes(out_dir + "/episodes.csv"));
           }, py::arg("out_dir"), py::arg("jobs") = 1, py::arg("shard") = 0, py::arg("shards") = 1,
           "Runs (or resumes) the sweep into out_dir as ctp sweep does, without figures; returns every row of its episodes.csv.");
  m.def("load_sweep", &io::load_sweep_file, py::arg("path"), "Reads a sweep file (YAML, docs/evaluation.md).");
  m.def("read_episodes", [](const std::string& path) { return rows_list(eval::read_episodes(path)); }, py::arg("path"),
        "The rows of an episodes.csv (ctp sweep, ctp merge) as dicts.");
}

}  // namespace

void bind_runs(py::module_& m) {
  bind_scenario(m);
  bind_sweep(m);
}

}  // namespace ctp::python
