#pragma once
// The building blocks' arguments and results: one converter for a 2-vector, one for a real number,
// one for a scenario, each a pybind11 caster that knows the argument's name, so every error names it.
#include <algorithm>
#include <cstddef>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "visforce/core/types.hpp"
#include "visforce/sim/scenario.hpp"

namespace visforce::python {

/// An argument's name as a template parameter: Vec2Arg<"q">.
template <std::size_t N>
struct ArgName {
  char text[N]{};
  constexpr ArgName(const char (&s)[N]) { std::copy_n(s, N, text); }  // NOLINT: implicit by design
};

/// `h` as a 2-vector: a numpy array of shape (2,) of a real dtype (float64 read in place, integer
/// and other float dtypes converted) or a sequence of 2 real numbers. TypeError for None, a bool,
/// complex, object, str or other non-numeric dtype; ValueError for another shape or a non-finite value.
Vec2 to_vec2(py::handle h, const char* name);
/// `h` as a finite real number (float, int or a numpy real scalar; not bool): TypeError/ValueError.
double to_real(py::handle h, const char* name);
/// `h` as a scenario: a Scenario, or the path (str or os.PathLike) of a scenario file, loaded.
Scenario to_scenario(py::handle h, const char* name);

/// New float64 arrays of shape (2,) and (2, 2) (C order) holding `v`, `m`.
py::array to_array(const Vec2& v);
py::array to_array(const Mat2& m);

template <ArgName Name>
struct Vec2Arg {
  Vec2 v = Vec2::Zero();
};
template <ArgName Name>
struct RealArg {
  double v = 0.0;
};
template <ArgName Name>
struct ScenarioArg {
  Scenario v;
};

void bind_controller(py::module_& m);  // PassivityController (blocks_controller.cpp)

}  // namespace visforce::python

namespace pybind11::detail {

// The casters throw from load(): the error names the argument, and no other overload is tried.
template <visforce::python::ArgName Name>
struct type_caster<visforce::python::Vec2Arg<Name>> {
  PYBIND11_TYPE_CASTER(visforce::python::Vec2Arg<Name>, const_name("Vector2"));
  bool load(handle src, bool) {
    value.v = visforce::python::to_vec2(src, Name.text);
    return true;
  }
  static handle cast(const visforce::python::Vec2Arg<Name>& a, return_value_policy, handle) {
    return make_tuple(a.v[0], a.v[1]).release();
  }
};

template <visforce::python::ArgName Name>
struct type_caster<visforce::python::RealArg<Name>> {
  PYBIND11_TYPE_CASTER(visforce::python::RealArg<Name>, const_name("float"));
  bool load(handle src, bool) {
    value.v = visforce::python::to_real(src, Name.text);
    return true;
  }
  static handle cast(const visforce::python::RealArg<Name>& a, return_value_policy, handle) {
    return PyFloat_FromDouble(a.v);
  }
};

template <visforce::python::ArgName Name>
struct type_caster<visforce::python::ScenarioArg<Name>> {
  PYBIND11_TYPE_CASTER(visforce::python::ScenarioArg<Name>, const_name("Scenario | str | os.PathLike"));
  bool load(handle src, bool) {
    value.v = visforce::python::to_scenario(src, Name.text);
    return true;
  }
  static handle cast(const visforce::python::ScenarioArg<Name>&, return_value_policy, handle) {
    return none().release();  // never a default value
  }
};

}  // namespace pybind11::detail
