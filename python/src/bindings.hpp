#pragma once
// The extension visforce._visforce: one bind_* per part of the library, and the conversions they share.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <pybind11/pybind11.h>

#include "visforce/sim/events.hpp"

namespace visforce::python {

namespace py = pybind11;

/// A JSON tree as Python objects (dict, list, float, int, bool, str, None), in the tree's key order.
py::object to_python(const nlohmann::ordered_json& value);

/// `overrides` as `--set` strings "KEY=VALUE": a mapping {key: value} (a str value is YAML text as
/// given, anything else is written as YAML flow text) or a sequence of "KEY=VALUE" strings.
/// Raises TypeError for anything else.
std::vector<std::string> override_strings(const py::handle& overrides);

/// f() with the GIL released (the long calls: runs, certificates), its result back with the GIL.
template <class F>
auto without_gil(F&& f) {
  std::optional<decltype(f())> r;
  {
    py::gil_scoped_release free;
    r.emplace(f());
  }
  return std::move(*r);
}

/// A run's events as a list of {t, kind, detail}.
py::list events_to_python(const std::vector<Event>& events);

void bind_errors(py::module_& m);    // ScenarioError, RenderingUnavailable
void bind_scenario(py::module_& m);  // Scenario
void bind_run(py::module_& m);       // run, run_many, RunResult
void bind_analysis(py::module_& m);  // certify, margins, tune
void bind_sweep(py::module_& m);     // sweep
void bind_blocks(py::module_& m);    // TwoLinkArm, Camera, Wall, PassivityController
void bind_export(py::module_& m);    // export_mjcf, plot
void bind_renamed(py::module_& m);   // _refuse_keywords, for visforce/_renamed.py
void bind_spatial(py::module_& m);   // SpatialScenario, and run and certify of one
void bind_view(py::module_& m);      // _Viewer, for visforce/_view.py (with VISFORCE_WITH_VIEW)

}  // namespace visforce::python
