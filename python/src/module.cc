// ctp._ctp: the Python module of ctp (python/ctp/__init__.py is its public face; docs/interop.md).

#include "bindings.h"
#include "ctp/common/error.h"

namespace ctp::python {

py::array_t<double> point_array(geometry::Vec2 p) {
  py::array_t<double> a(2);
  auto r = a.mutable_unchecked<1>();
  r(0) = p.x;
  r(1) = p.y;
  return a;
}

py::array_t<double> points_array(const std::vector<geometry::Vec2>& points) {
  py::array_t<double> a({static_cast<py::ssize_t>(points.size()), static_cast<py::ssize_t>(2)});
  auto r = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < points.size(); ++i) {
    r(static_cast<py::ssize_t>(i), 0) = points[i].x;
    r(static_cast<py::ssize_t>(i), 1) = points[i].y;
  }
  return a;
}

geometry::Vec2 to_vec2(const py::handle& xy) {
  const py::sequence s = py::reinterpret_borrow<py::sequence>(xy);
  if (py::len(s) != 2) throw InvalidInputError("expected a point (x, y), got " + std::to_string(py::len(s)) + " numbers");
  return {s[0].cast<double>(), s[1].cast<double>()};
}

py::object json_to_python(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null: return py::none();
    case nlohmann::json::value_t::boolean: return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer: return py::int_(j.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned: return py::int_(j.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float: return py::float_(j.get<double>());
    case nlohmann::json::value_t::string: return py::str(j.get<std::string>());
    case nlohmann::json::value_t::array: {
      py::list l;
      for (const auto& e : j) l.append(json_to_python(e));
      return l;
    }
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (const auto& [k, v] : j.items()) d[py::str(k)] = json_to_python(v);
      return d;
    }
    default: return py::none();
  }
}

}  // namespace ctp::python

PYBIND11_MODULE(_ctp, m) {
  namespace py = pybind11;
  m.doc() = "ctp: critical-turning-point left turns at unsignalized intersections (C++ core)";
  // Bad input names the file, line or field and what was expected, as the command line's errors do.
  static py::exception<ctp::InvalidInputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<ctp::GeometryError> geometry_error(m, "GeometryError", PyExc_ValueError);
  static py::exception<ctp::Error> error(m, "Error", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ctp::InvalidInputError& e) {
      input_error(e.what());
    } catch (const ctp::GeometryError& e) {
      geometry_error(e.what());
    } catch (const ctp::Error& e) {
      error(e.what());
    }
  });
  ctp::python::bind_geometry(m);
  ctp::python::bind_planner(m);
  ctp::python::bind_runs(m);
}
