#pragma once
// The pieces of the Python module ctp._ctp (python/ctp/__init__.py re-exports them) and the
// conversions they share: points as numpy arrays, JSON as Python objects, names as enums.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ctp/common/enum_names.h"
#include "ctp/geometry/vec2.h"

namespace ctp::python {

namespace py = pybind11;

/// Paths, the critical zone, CTPs, routes, conflict regions and intersections (bind_geometry.cc).
void bind_geometry(py::module_& m);
/// The planner stepped on the caller's observations, and its decisions (bind_planner.cc).
void bind_planner(py::module_& m);
/// Scenarios and sweeps run whole, with their steps and rows (bind_runs.cc).
void bind_runs(py::module_& m);

/// A point as a numpy array of shape (2,).
py::array_t<double> point_array(geometry::Vec2 p);
/// Points as a numpy array of shape (n, 2).
py::array_t<double> points_array(const std::vector<geometry::Vec2>& points);
/// A point from anything with two numbers (a tuple, a list, a numpy array).
geometry::Vec2 to_vec2(const py::handle& xy);
/// A JSON value as Python's None, bool, int, float, str, list or dict.
py::object json_to_python(const nlohmann::json& j);

/// An enum from its name (as the files spell it); throws the project's InvalidInputError naming
/// `field` and the accepted names.
template <class E>
E named(const std::string& text, const std::string& field) {
  return parse_named<E>(text, field);
}
template <class E>
std::string name(E value) {
  return std::string(name_of(value));
}

}  // namespace ctp::python
