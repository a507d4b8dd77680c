// The integration point for other simulators: the left-turn planner stepped on observations the
// caller makes (scene::Perception), returning its decision, its belief over each vehicle's
// intention and the values of its root actions. The search runs without the GIL.

#include <pybind11/stl.h>

#include "bindings.h"
#include "ctp/common/error.h"
#include "ctp/common/params_json.h"
#include "ctp/eval/scenario.h"
#include "ctp/io/params_yaml.h"
#include "ctp/io/scenario_file.h"
#include "ctp/leftturn/planner.h"

namespace ctp::python {

namespace {

using intersection::Intersection;

/// A planner with its intersection and its default budget per decision.
struct PyPlanner {
  std::unique_ptr<leftturn::Planner> planner;
  pomdp::Budget budget;
};

PyPlanner planner_from_scenario(const eval::Scenario& s) {
  return {std::make_unique<leftturn::Planner>(Intersection(s.intersection), eval::planner_params(s)), s.budget};
}

/// `planner` is a scenario file's `planner:` section as a dict (docs/scenarios.md), read with the
/// files' own checks; the ego's size and the seed as a scenario gives them.
PyPlanner planner_from_params(const Intersection& x, const py::object& planner, std::uint64_t seed, double length_m, double width_m) {
  eval::Scenario s;
  s.intersection = x.spec();
  s.seed = seed;
  s.ego.size = {length_m, width_m};
  if (!planner.is_none()) {
    const std::string text = py::module_::import("json").attr("dumps")(planner).cast<std::string>();
    const io::YamlValue root = io::YamlValue::load_string(text, "planner");
    io::FieldLocations where;
    try {
      io::read_planner(root, s, ".", where);
      s.planner.validate("planner");
      s.budget.validate("planner.budget");
      s.intersection.paths.validate("planner");
    } catch (const FieldError& e) {
      where.fail(e, root);
    }
  }
  s.ego.validate("ego");
  return planner_from_scenario(s);
}

scene::PerceivedVehicle make_vehicle(int id, const std::string& approach, const py::handle& position, double speed_mps, int lane,
                                     double length_m, double width_m) {
  scene::PerceivedVehicle v;
  v.id = id;
  v.approach = named<intersection::Arm>(approach, "approach");
  v.lane = lane;
  v.position = to_vec2(position);
  v.speed_mps = speed_mps;
  v.size = {length_m, width_m};
  return v;
}

leftturn::PlannerDecision step(PyPlanner& p, double ego_s_m, double ego_v_mps, int ego_path, const py::list& others,
                               std::optional<std::uint64_t> iterations, std::optional<double> time_ms) {
  scene::Perception in;
  in.ego_s_m = ego_s_m;
  in.ego_v_mps = ego_v_mps;
  in.ego_path = ego_path;
  in.others.reserve(others.size());
  for (const py::handle& o : others) in.others.push_back(o.cast<const scene::PerceivedVehicle&>());
  pomdp::Budget budget = p.budget;
  if (iterations || time_ms) {
    budget = {iterations.value_or(0), time_ms.value_or(0.0)};
    budget.validate("budget");
  }
  py::gil_scoped_release free;
  return p.planner->step(in, budget);
}

py::array_t<double> beliefs_array(const scene::Decision& d) {
  py::array_t<double> a({static_cast<py::ssize_t>(d.beliefs.size()), static_cast<py::ssize_t>(scene::kNumIntentions)});
  auto r = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < d.beliefs.size(); ++i) {
    for (std::size_t k = 0; k < d.beliefs[i].size(); ++k) r(static_cast<py::ssize_t>(i), static_cast<py::ssize_t>(k)) = d.beliefs[i][k];
  }
  return a;
}

py::array_t<double> root_actions_array(const scene::Decision& d) {
  py::array_t<double> a({static_cast<py::ssize_t>(d.root_actions.size()), static_cast<py::ssize_t>(4)});
  auto r = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < d.root_actions.size(); ++i) {
    const auto k = static_cast<py::ssize_t>(i);
    r(k, 0) = d.root_actions[i].accel_mps2;
    r(k, 1) = d.root_actions[i].turn ? 1.0 : 0.0;
    r(k, 2) = static_cast<double>(d.root_actions[i].visits);
    r(k, 3) = d.root_actions[i].q;
  }
  return a;
}

void bind_decision(py::module_& m) {
  py::class_<scene::Decision>(m, "Decision", "One decision of a planner and why it was taken (a step of steps.csv).")
      .def_readonly("accel_mps2", &scene::Decision::accel_mps2, "the commanded acceleration")
      .def_readonly("turn", &scene::Decision::turn, "turn onto `path` now")
      .def_readonly("path", &scene::Decision::path, "committed path after this decision (-1: none yet); index into Planner.paths")
      .def_readonly("fallback", &scene::Decision::fallback)
      .def_readonly("shielded", &scene::Decision::shielded)
      .def_readonly("no_safe_action", &scene::Decision::no_safe_action)
      .def_readonly("safe_share", &scene::Decision::safe_share)
      .def_readonly("search_accel_mps2", &scene::Decision::search_accel_mps2)
      .def_readonly("search_turn", &scene::Decision::search_turn)
      .def_readonly("planning_ms", &scene::Decision::planning_ms, "the whole decision, wall time")
      .def_readonly("iterations", &scene::Decision::iterations)
      .def_readonly("vehicle_ids", &scene::Decision::vehicle_ids, "the caller's ids, in the order of `beliefs`")
      .def_property_readonly("beliefs", &beliefs_array, "belief over each vehicle's intention: array (n, 3), columns left, straight, right")
      .def_property_readonly("root_actions", &root_actions_array,
                             "the search's root actions: array (n, 4), columns accel_mps2, turn (0/1), visits, q")
      .def("belief", [](const scene::Decision& d, int id) {
             for (std::size_t i = 0; i < d.vehicle_ids.size(); ++i) {
               if (d.vehicle_ids[i] == id) return py::array_t<double>(3, d.beliefs[i].data());
             }
             throw InvalidInputError("belief: no vehicle with id " + std::to_string(id) + " in this decision");
           }, py::arg("vehicle_id"), "belief over the vehicle's intention (left, straight, right)")
      .def("__repr__", [](const scene::Decision& d) {
        return "<ctp.Decision accel " + std::to_string(d.accel_mps2) + " m/s2" + (d.turn ? ", turn" : "") + ", path " + std::to_string(d.path) + ">";
      });
  py::class_<leftturn::PlannerDecision, scene::Decision>(m, "PlannerDecision", "A decision with the search's diagnostics.")
      .def_readonly("fallback_reason", &leftturn::PlannerDecision::fallback_reason)
      .def_property_readonly("root_value", [](const leftturn::PlannerDecision& d) { return d.stats.root_value; }, "V(root)")
      .def_property_readonly("tree_nodes", [](const leftturn::PlannerDecision& d) { return d.stats.tree_nodes; })
      .def_property_readonly("search_ms", [](const leftturn::PlannerDecision& d) { return d.stats.time_ms; });
}

void bind_planner_class(py::module_& m) {
  py::class_<scene::PerceivedVehicle>(m, "Vehicle", "Another vehicle as the ego perceives it at a decision.")
      .def(py::init(&make_vehicle), py::arg("id"), py::arg("approach"), py::arg("position"), py::arg("speed_mps"), py::arg("lane") = 0,
           py::arg("length_m") = 4.6, py::arg("width_m") = 1.85,
           "id: a stable track id of your choosing; approach: the arm it arrives on (north, east, south, west); "
           "position: its centre (x, y), world frame; lane: its inbound lane (0: next to the centreline).")
      .def_readwrite("id", &scene::PerceivedVehicle::id)
      .def_readwrite("lane", &scene::PerceivedVehicle::lane)
      .def_readwrite("speed_mps", &scene::PerceivedVehicle::speed_mps)
      .def_property("position", [](const scene::PerceivedVehicle& v) { return point_array(v.position); },
                    [](scene::PerceivedVehicle& v, const py::handle& xy) { v.position = to_vec2(xy); })
      .def_property_readonly("approach", [](const scene::PerceivedVehicle& v) { return name(v.approach); });

  py::class_<scene::EgoPath>(m, "EgoPath", "One of the ego's paths (s = 0 at its stop line) and where it turns, exits and ends.")
      .def_readonly("name", &scene::EgoPath::name)
      .def_readonly("path", &scene::EgoPath::path)
      .def_readonly("turn_s_m", &scene::EgoPath::turn_s_m)
      .def_readonly("exit_s_m", &scene::EgoPath::exit_s_m)
      .def_readonly("goal_s_m", &scene::EgoPath::goal_s_m);

  py::class_<PyPlanner>(m, "Planner",
                        "The left-turn POMDP planner (ABT or POMCP over the CTP or baseline paths), stepped on your observations.")
      .def(py::init(&planner_from_params), py::arg("intersection"), py::arg("planner") = py::none(), py::arg("seed") = 1,
           py::arg("ego_length_m") = 4.6, py::arg("ego_width_m") = 1.85,
           "planner: a scenario file's planner section as a dict (docs/scenarios.md), e.g. {'solver': 'pomcp', 'budget': {'iterations': 500}}.")
      .def_static("from_scenario", &planner_from_scenario, py::arg("scenario"), "The planner a scenario runs, with its seed and budget.")
      .def("step", &step, py::arg("ego_s_m"), py::arg("ego_v_mps"), py::arg("ego_path") = -1, py::arg("others") = py::list(),
           py::arg("iterations") = py::none(), py::arg("time_ms") = py::none(),
           "One decision. ego_s_m: along the ego's path, 0 at its stop line; ego_path: the committed path (-1: still on the "
           "approach); others: the Vehicles seen now. The budget defaults to the planner's.")
      .def("set_executed", [](PyPlanner& p, double a, bool turn) { p.planner->set_executed(a, turn); }, py::arg("accel_mps2"), py::arg("turn"),
           "Tells the planner the action actually carried out after its last decision (when something else drove).")
      .def_property_readonly("paths", [](const PyPlanner& p) { return p.planner->scene().ego_paths(); })
      .def("speed_limit", [](const PyPlanner& p, int path, double s_m) { return p.planner->scene().speed_limit(path, s_m); },
           py::arg("path"), py::arg("s_m"), "The ego's speed envelope at s_m on `path` (-1: uncommitted), m/s.")
      .def_property_readonly("decision_step_s", [](const PyPlanner& p) { return p.planner->params().model.step_s; })
      .def_property_readonly("max_speed_mps", [](const PyPlanner& p) { return p.planner->params().model.max_speed_mps; })
      .def_property_readonly("budget", [](const PyPlanner& p) { return py::make_tuple(p.budget.iterations, p.budget.time_ms); },
                             "(iterations, time_ms) per decision; 0: no limit of that kind")
      .def_property_readonly("steps", [](const PyPlanner& p) { return p.planner->steps(); })
      .def("params", [](const PyPlanner& p) { return json_to_python(params::params_json(p.planner->params())); },
           "Every planner parameter, resolved.");
}

}  // namespace

void bind_planner(py::module_& m) {
  bind_decision(m);
  bind_planner_class(m);
}

}  // namespace ctp::python
