// visforce._visforce: the compiled half of the Python package (the other half is visforce/*.py).
#include "bindings.hpp"

#include "visforce/version.hpp"

PYBIND11_MODULE(_visforce, m) {
  m.doc() = "visforce's library from Python: scenarios, runs, certificates, margins, tuning, sweeps and the "
            "controller's building blocks. Import the package `visforce`, not this module.";
  m.attr("__version__") = visforce::kVersion;
  visforce::python::bind_errors(m);
  visforce::python::bind_scenario(m);
  visforce::python::bind_run(m);
  visforce::python::bind_analysis(m);
  visforce::python::bind_sweep(m);
  visforce::python::bind_blocks(m);
}
