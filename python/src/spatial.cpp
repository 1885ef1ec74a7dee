// visforce.SpatialScenario, and visforce.run and visforce.certify of one (docs/three-d.md): the
// three-dimensional loop from Python, its trajectory as numpy views of one column-major table.
#include <memory>
#include <optional>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.hpp"
#include "visforce/config.hpp"
#include "visforce/io/scenario_file.hpp"
#if VISFORCE_HAS_URDF
#include "visforce/analysis/spatial_certify.hpp"
#include "visforce/io/spatial_output.hpp"
#include "visforce/io/spatial_scenario_file.hpp"
#include "visforce/run/run_spatial.hpp"
#endif

namespace visforce::python {

#if VISFORCE_HAS_URDF
namespace {

// One finished three-dimensional run: its scenario, loop and result, and trajectory.csv's values
// column after column (−0 as +0, as the text has them).
struct SpatialRunHandle {
  SpatialScenario scenario;
  std::shared_ptr<const SpatialClosedLoop> loop;
  std::shared_ptr<const SpatialSimulationResult> result;
  std::shared_ptr<const nlohmann::ordered_json> summary;  ///< summary.json (a MuJoCo run's has its comparison)
  std::vector<std::string> columns;
  std::shared_ptr<const std::vector<double>> table;
};

SpatialRunHandle run_spatial(const SpatialScenario& sc) {
  SpatialRunHandle h{sc, std::make_shared<const SpatialClosedLoop>(make_spatial_loop(sc)), nullptr, nullptr, {}, nullptr};
  SpatialRunResult run = run_spatial_scenario(sc, *h.loop);
  h.result = std::make_shared<const SpatialSimulationResult>(std::move(run.simulation));
  h.summary = std::make_shared<const nlohmann::ordered_json>(std::move(run.summary));
  const bool sampled = h.result->sensing.has_value();
  const bool estimated = h.result->estimated;
  h.columns = spatial_trajectory_columns(h.loop->dof(), sampled, estimated);
  const std::size_t n = h.result->samples.size(), m = h.columns.size();
  auto table = std::make_shared<std::vector<double>>(n * m);
  std::vector<double> row;
  for (std::size_t k = 0; k < n; ++k) {
    spatial_trajectory_row(h.result->samples[k], row, sampled, estimated);
    for (std::size_t j = 0; j < m; ++j) (*table)[j * n + k] = row[j];
  }
  h.table = std::move(table);
  return h;
}

}  // namespace
#endif

void bind_spatial(py::module_& m) {
  m.def("_names_spatial_task", &names_spatial_task, py::arg("path"),
        "Whether the scenario file has a task section (a three-dimensional scenario).");
#if VISFORCE_HAS_URDF
  py::class_<SpatialScenario>(m, "SpatialScenario", R"doc(
A validated three-dimensional scenario (a file with `task: {space: spatial, ...}`, docs/three-d.md),
read with the command line's reader and its rules. Build one with SpatialScenario.load(path); a bad
key or value raises ScenarioError listing every problem.)doc")
      .def_static(
          "load",
          [](const std::filesystem::path& path, const py::object& overrides) {
            const std::vector<std::string> sets = overrides.is_none() ? std::vector<std::string>{} : override_strings(overrides);
            return load_spatial_scenario_file(path.string(), sets);
          },
          py::arg("path"), py::arg("overrides") = py::none(),
          "Reads the file with `overrides` ({key: value} or [\"KEY=VALUE\"], as --set). Raises ScenarioError.")
      .def_property_readonly("name", [](const SpatialScenario& sc) { return sc.name; }, "The scenario's name.")
      .def_property_readonly("dof", [](const SpatialScenario& sc) { return static_cast<int>(sc.q0.size()); },
                             "The arm's joints.")
      .def(
          "to_dict", [](const SpatialScenario& sc) { return to_python(spatial_scenario_to_json(sc)); },
          "The resolved scenario as a dict (summary.json's resolved_scenario).")
      .def(
          "to_yaml", [](const SpatialScenario& sc) { return scenario_yaml_of(spatial_scenario_to_json(sc)); },
          "The resolved scenario as YAML (`visforce validate --dump-scenario`).")
      .def("__repr__", [](const SpatialScenario& sc) { return "<visforce.SpatialScenario '" + sc.name + "'>"; });

  py::class_<SpatialRunHandle>(m, "_SpatialRunResult", "The compiled half of visforce.Run for a three-dimensional run.")
      .def_readonly("scenario", &SpatialRunHandle::scenario, "The scenario that ran.")
      .def_readonly("columns", &SpatialRunHandle::columns, "trajectory.csv's columns, in order.")
      .def(
          "column",
          [](const py::object& self, std::size_t i) {
            const auto& h = self.cast<const SpatialRunHandle&>();
            if (i >= h.columns.size()) throw py::index_error("column " + std::to_string(i) + " of " + std::to_string(h.columns.size()));
            const std::size_t n = h.result->samples.size();
            py::array view(py::dtype::of<double>(), {static_cast<py::ssize_t>(n)}, {static_cast<py::ssize_t>(sizeof(double))},
                           n == 0 ? nullptr : h.table->data() + i * n, self);
            view.attr("flags").attr("writeable") = false;
            return view;
          },
          py::arg("i"), "Column i as a read-only float64 view, shape (samples,).")
      .def_property_readonly(
          "status", [](const SpatialRunHandle& h) { return to_string(h.result->status); }, "The run's status.")
      .def_property_readonly(
          "summary", [](const SpatialRunHandle& h) { return to_python(*h.summary); },
          "summary.json's content.")
      .def_property_readonly(
          "events",
          [](const SpatialRunHandle& h) { return events_to_python(h.result->events); },
          "The run's events.")
      .def_property_readonly("steps", [](const SpatialRunHandle& h) { return h.result->steps; }, "Accepted integrator steps.")
      .def(
          "write",
          [](const SpatialRunHandle& h, const std::filesystem::path& dir, bool save_frames) {
            if (save_frames) throw py::value_error("save_frames: a three-dimensional run has no rendered camera yet");
            py::gil_scoped_release free;
            write_spatial_run(*h.result, h.loop->dof(), *h.summary, dir);
          },
          py::arg("folder"), py::arg("save_frames") = false, "The files of `visforce run --out folder`.");

  m.def(
      "_run_spatial",
      [](const SpatialScenario& sc) { return without_gil([&] { return run_spatial(sc); }); },
      py::arg("scenario"), "The three-dimensional run with the GIL released; visforce.run wraps it.");
  m.def(
      "_certify_spatial",
      [](const SpatialScenario& sc) {
        const SpatialCertificate c = without_gil([&] { return certify_spatial(sc); });
        return py::make_tuple(to_python(spatial_certificate_json(c)), spatial_certificate_table(c));
      },
      py::arg("scenario"), "certify_spatial with the GIL released: certificate.json as a dict, and the table.");
#endif
}

}  // namespace visforce::python
