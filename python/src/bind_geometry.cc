// The high level as Python sees it: intersections (parametric files or a Lanelet2 map's movement),
// their critical zone, CTPs, candidate and baseline paths, routes and conflict regions. Points and
// sampled paths are numpy arrays, in the world frame (metres, x east, y north; docs/frames-and-units.md).

#include <pybind11/stl.h>

#include "bindings.h"
#include "ctp/intersection/conflict.h"
#include "ctp/intersection/intersection.h"
#include "ctp/io/intersection_file.h"
#include "ctp/io/scenario_file.h"

namespace ctp::python {

namespace {

using intersection::Intersection;

/// (n, 4) array of samples: s_m, x_m, y_m, heading_rad.
py::array_t<double> samples_array(const geometry::Path& p, double spacing_m) {
  if (!(spacing_m > 0.0)) throw InvalidInputError("spacing_m: expected a positive number of metres");
  const std::vector<geometry::PathSample> s = p.sample(spacing_m);
  py::array_t<double> a({static_cast<py::ssize_t>(s.size()), static_cast<py::ssize_t>(4)});
  auto r = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto k = static_cast<py::ssize_t>(i);
    r(k, 0) = s[i].s_m;
    r(k, 1) = s[i].point.x;
    r(k, 2) = s[i].point.y;
    r(k, 3) = s[i].heading_rad;
  }
  return a;
}

void bind_path(py::module_& m) {
  py::class_<geometry::Path>(m, "Path", "A path of lines and arcs with its Frenet frame (s along it from its start, d to its left), metres.")
      .def_property_readonly("length_m", &geometry::Path::length_m)
      .def("point_at", [](const geometry::Path& p, double s_m) { return point_array(p.point_at(s_m)); }, py::arg("s_m"),
           "The point at arc length s_m, shape (2,); beyond either end the path goes on along its end tangent.")
      .def("heading_at", &geometry::Path::heading_at, py::arg("s_m"), "Heading at s_m, radians from east, anticlockwise.")
      .def("curvature_at", &geometry::Path::curvature_at, py::arg("s_m"), "Curvature at s_m, 1/m (positive: turning left).")
      .def("sample", &samples_array, py::arg("spacing_m") = 0.5,
           "Samples every spacing_m and at the end: array (n, 4) of s_m, x_m, y_m, heading_rad.")
      .def("to_frenet", [](const geometry::Path& p, const py::handle& xy) {
             const geometry::FrenetPoint f = p.to_frenet(to_vec2(xy));
             return py::make_tuple(f.s_m, f.d_m);
           }, py::arg("xy"), "Frenet coordinates (s_m, d_m) of a world point.");
}

void bind_zone(py::module_& m) {
  using intersection::CriticalZone;
  py::class_<CriticalZone>(m, "CriticalZone", "The region every turning path covers (paper, Fig. 1 (a)); L_m = |AC|.")
      .def_property_readonly("A", [](const CriticalZone& z) { return point_array(z.A); })
      .def_property_readonly("B", [](const CriticalZone& z) { return point_array(z.B); })
      .def_property_readonly("C", [](const CriticalZone& z) { return point_array(z.C); })
      .def_property_readonly("D", [](const CriticalZone& z) { return point_array(z.D); })
      .def_property_readonly("E", [](const CriticalZone& z) { return point_array(z.E); })
      .def_readonly("L_m", &CriticalZone::L_m)
      .def_readonly("exit_span_m", &CriticalZone::exit_span_m)
      .def_readonly("turn_angle_rad", &CriticalZone::turn_angle_rad)
      .def_property_readonly("polygon", [](const CriticalZone& z) { return points_array(z.polygon); }, "Outline A, C, E, D, B: (n, 2).")
      .def_property_readonly("square", [](const CriticalZone& z) { return points_array({z.square.begin(), z.square.end()}); });
  using intersection::Ctp;
  py::class_<Ctp>(m, "Ctp", "A critical turning point: where candidate path `index` leaves the approach.")
      .def_readonly("index", &Ctp::index, "1-based, as in the paper (ctp1 is the earliest)")
      .def_readonly("ratio", &Ctp::ratio)
      .def_readonly("distance_m", &Ctp::distance_m, "from A along the approach")
      .def_property_readonly("position", [](const Ctp& c) { return point_array(c.position); })
      .def_readonly("radius_m", &Ctp::radius_m);
  using intersection::TurnPaths;
  py::class_<TurnPaths>(m, "TurnPaths", "The high level of one turn: zone, CTPs, candidate paths (s = 0 at A) and the baseline.")
      .def_readonly("zone", &TurnPaths::zone)
      .def_readonly("ctps", &TurnPaths::ctps)
      .def_readonly("candidates", &TurnPaths::candidates)
      .def_readonly("baseline", &TurnPaths::baseline)
      .def_property_readonly("goal", [](const TurnPaths& t) { return point_array(t.goal); })
      .def_readonly("baseline_radius_m", &TurnPaths::baseline_radius_m);
  using intersection::ConflictRegion;
  py::class_<ConflictRegion>(m, "ConflictRegion", "Where two paths come closer than a distance: s intervals on both.")
      .def_property_readonly("ego_s_m", [](const ConflictRegion& c) { return py::make_tuple(c.ego_s.begin_m, c.ego_s.end_m); })
      .def_property_readonly("other_s_m", [](const ConflictRegion& c) { return py::make_tuple(c.other_s.begin_m, c.other_s.end_m); })
      .def_readonly("min_distance_m", &ConflictRegion::min_distance_m);
  using intersection::Route;
  py::class_<Route>(m, "Route", "Another vehicle's route for one approach and intention (s = 0 on its stop line).")
      .def_readonly("name", &Route::name)
      .def_property_readonly("approach", [](const Route& r) { return name(r.approach); })
      .def_property_readonly("intention", [](const Route& r) { return name(r.intention); })
      .def_property_readonly("exit_arm", [](const Route& r) { return name(r.exit_arm); })
      .def_readonly("entry_lane", &Route::entry_lane)
      .def_readonly("exit_lane", &Route::exit_lane)
      .def_readonly("path", &Route::path);
}

py::list markings_list(const Intersection& x) {
  static constexpr const char* kKinds[] = {"centre_line", "lane_line", "stop_line", "edge"};
  py::list out;
  for (const intersection::Marking& mk : x.markings()) out.append(py::make_tuple(kKinds[static_cast<int>(mk.kind)], point_array(mk.a), point_array(mk.b)));
  return out;
}

py::array_t<double> surfaces_array(const Intersection& x) {
  const auto quads = x.road_surfaces();
  py::array_t<double> a({static_cast<py::ssize_t>(quads.size()), static_cast<py::ssize_t>(4), static_cast<py::ssize_t>(2)});
  auto r = a.mutable_unchecked<3>();
  for (std::size_t i = 0; i < quads.size(); ++i) {
    for (std::size_t k = 0; k < 4; ++k) {
      r(static_cast<py::ssize_t>(i), static_cast<py::ssize_t>(k), 0) = quads[i][k].x;
      r(static_cast<py::ssize_t>(i), static_cast<py::ssize_t>(k), 1) = quads[i][k].y;
    }
  }
  return a;
}

void bind_intersection(py::module_& m) {
  py::class_<Intersection>(m, "Intersection",
                           "An intersection the planner can drive: parametric (Intersection(), load_intersection) or a "
                           "left-turn movement of a Lanelet2 map (load_map_movement).")
      .def(py::init([] { return Intersection(intersection::IntersectionSpec{}); }), "The default intersection (data/intersections/default.yaml).")
      .def_property_readonly("name", [](const Intersection& x) { return x.spec().name; })
      .def_property_readonly("is_map", [](const Intersection& x) { return x.site() != nullptr; })
      .def_property_readonly("traffic", [](const Intersection& x) { return name(x.spec().traffic); })
      .def_property_readonly("ego_approach", [](const Intersection& x) { return name(x.spec().ego_approach); })
      .def("turn_paths", &Intersection::ego_paths, "Critical zone, CTPs, candidate paths and baseline of the ego's turn.")
      .def("routes", &Intersection::routes, "Every other vehicle's route (approach and intention).")
      .def("route", [](const Intersection& x, const std::string& approach, int lane, const std::string& intention) {
             return x.route_from(named<intersection::Arm>(approach, "approach"), lane, named<intersection::Intention>(intention, "intention"));
           }, py::arg("approach"), py::arg("lane") = 0, py::arg("intention") = "straight",
           "The route from inbound lane `lane` of `approach` (north, east, south, west) for `intention` (left, straight, right).")
      .def("conflicts", [](const Intersection& x, const geometry::Path& ego, const geometry::Path& other, std::optional<double> distance_m) {
             return intersection::conflict_regions(ego, other, distance_m.value_or(x.spec().paths.conflict_distance_m));
           }, py::arg("ego"), py::arg("other"), py::arg("distance_m") = py::none(),
           "Conflict regions of two paths (centrelines closer than distance_m; default the intersection's conflict_distance_m).")
      .def("road_surfaces", &surfaces_array, "Road surface quadrilaterals for drawing: array (n, 4, 2).")
      .def("markings", &markings_list, "Lane markings for drawing: a list of (kind, a, b).")
      .def("__repr__", [](const Intersection& x) { return "<ctp.Intersection '" + x.spec().name + "'>"; });

  m.def("load_intersection", [](const std::string& path) { return Intersection(io::load_intersection_file(path)); }, py::arg("path"),
        "Reads an intersection file (YAML, docs/intersection.md).");
  m.def("load_map_movement", [](const std::string& map_file, const std::string& movement, double route_beyond_m) {
          // The scenario files' `intersection: {map: ..., movement: ...}`, with their checks and messages.
          nlohmann::json j = {{"map", map_file}, {"route_beyond_m", route_beyond_m}};
          if (!movement.empty()) j["movement"] = movement;
          return Intersection(io::parse_map_intersection(io::YamlValue::load_string(j.dump(), "load_map_movement"), "."));
        }, py::arg("map_file"), py::arg("movement") = "", py::arg("route_beyond_m") = 30.0,
        "A left-turn movement (e.g. 'S>E'; empty: the map's first) of a Lanelet2 map (OSM XML) as an intersection.");
}

}  // namespace

void bind_geometry(py::module_& m) {
  bind_path(m);
  bind_zone(m);
  bind_intersection(m);
}

}  // namespace ctp::python
