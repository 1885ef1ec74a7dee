// visforce._visforce: the compiled half of the Python package (the other half is visforce/*.py).
#include <string>

#include "bindings.hpp"

#include "visforce/version.hpp"

PYBIND11_MODULE(_visforce, m) {
  m.doc() = "visforce's library from Python: scenarios, runs, certificates, margins, tuning, sweeps, MJCF "
            "export, figures and the controller's building blocks. Import the package `visforce`, not this module.";
  m.attr("__version__") = visforce::kVersion;
  visforce::python::bind_errors(m);
  visforce::python::bind_scenario(m);
  visforce::python::bind_run(m);
  visforce::python::bind_analysis(m);
  visforce::python::bind_sweep(m);
  visforce::python::bind_blocks(m);
  visforce::python::bind_export(m);
  visforce::python::bind_renamed(m);
  visforce::python::bind_spatial(m);
  visforce::python::bind_view(m);
  // The public classes and exceptions under the name users import them by (visforce.Scenario, not
  // visforce._visforce.Scenario): in help(), in tracebacks and in pickles.
  for (const auto& item : m.attr("__dict__").cast<pybind11::dict>()) {
    const std::string name = pybind11::str(item.first);
    if (!name.empty() && name[0] != '_' && pybind11::isinstance<pybind11::type>(item.second)) {
      item.second.attr("__module__") = "visforce";
    }
  }
}
