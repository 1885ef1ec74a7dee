// visforce.run and visforce.run_many: run_scenario with the GIL released, the samples as one numpy block.
#include <exception>
#include <memory>
#include <optional>

#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.hpp"
#include "visforce/io/output.hpp"
#include "visforce/run/run_scenario.hpp"
#include "visforce/run/write_run.hpp"

namespace visforce::python {
namespace {

// One finished run: the scenario, the C++ result (kept for write()), and its trajectory as one
// C-contiguous float64 block of (columns × samples), so that each column is a contiguous view.
struct RunHandle {
  Scenario scenario;
  std::shared_ptr<const RunResult> result;
  std::vector<std::string> columns;
  py::array_t<double> data;
};

// Called with the GIL held (it makes the numpy block); fills it with the GIL released.
RunHandle make_handle(const Scenario& sc, RunResult&& r) {
  RunHandle h{sc, std::make_shared<const RunResult>(std::move(r)), {}, {}};
  const SimulationResult& sim = h.result->simulation;
  h.columns = trajectory_columns(sim);
  const std::size_t nc = h.columns.size(), n = sim.samples.size();
  h.data = py::array_t<double>({static_cast<py::ssize_t>(nc), static_cast<py::ssize_t>(n)});
  double* out = h.data.mutable_data();
  {
    py::gil_scoped_release free;
    std::vector<double> row(nc);
    for (std::size_t k = 0; k < n; ++k) {
      trajectory_row(sim, sim.samples[k], row.data());
      for (std::size_t c = 0; c < nc; ++c) out[c * n + k] = row[c];
    }
  }
  return h;
}

py::list events_of(const SimulationResult& r) {
  py::list out;
  for (const Event& e : r.events) {
    py::dict d;
    d["t"] = e.t;
    d["kind"] = to_string(e.kind);
    d["detail"] = e.detail;
    out.append(std::move(d));
  }
  return out;
}

}  // namespace

void bind_run(py::module_& m) {
  py::class_<RunHandle>(m, "_RunResult", "The compiled half of visforce.Run; use visforce.Run's attributes.")
      .def_readonly("scenario", &RunHandle::scenario, "The scenario that ran.")
      .def_readonly("columns", &RunHandle::columns, "trajectory.csv's columns, in order.")
      .def_readonly("data", &RunHandle::data, "The trajectory, (columns x samples) float64.")
      .def_property_readonly(
          "status", [](const RunHandle& h) { return to_string(h.result->simulation.status); }, "The run's status.")
      .def_property_readonly(
          "summary", [](const RunHandle& h) { return to_python(h.result->summary); }, "summary.json's content.")
      .def_property_readonly(
          "events", [](const RunHandle& h) { return events_of(h.result->simulation); }, "The run's events.")
      .def_property_readonly(
          "steps", [](const RunHandle& h) { return h.result->simulation.steps; }, "Accepted integrator steps.")
      .def(
          "write",
          [](const RunHandle& h, const std::filesystem::path& dir, bool save_frames) {
            py::gil_scoped_release free;
            write_run(h.scenario, *h.result, dir, save_frames);
          },
          py::arg("folder"), py::arg("save_frames") = false, "The files of `visforce run --out folder`.");

  m.def(
      "_run",
      [](const Scenario& sc) {
        std::optional<RunResult> r;
        {
          py::gil_scoped_release free;
          r.emplace(run_scenario(sc));
        }
        return make_handle(sc, std::move(*r));
      },
      py::arg("scenario"), "run_scenario with the GIL released; visforce.run wraps it.");

  m.def(
      "_run_many",
      [](const std::vector<Scenario>& scenarios, unsigned threads) {
        std::vector<std::optional<RunResult>> results(scenarios.size());
        std::vector<std::exception_ptr> errors(scenarios.size());
        {
          py::gil_scoped_release free;
          // Each run is independent and deterministic, so the results do not depend on the thread count.
          tbb::task_arena arena(threads == 0 ? tbb::task_arena::automatic : static_cast<int>(threads));
          arena.execute([&] {
            tbb::parallel_for(std::size_t{0}, scenarios.size(), [&](std::size_t i) {
              try {
                results[i].emplace(run_scenario(scenarios[i]));
              } catch (...) {
                errors[i] = std::current_exception();
              }
            });
          });
        }
        // The first failure in input order, after every run has finished.
        for (const auto& e : errors) {
          if (e) std::rethrow_exception(e);
        }
        py::list out;
        for (std::size_t i = 0; i < scenarios.size(); ++i) out.append(make_handle(scenarios[i], std::move(*results[i])));
        return out;
      },
      py::arg("scenarios"), py::arg("threads") = 0,
      "run_scenario of each, in parallel on `threads` threads (0: every core); visforce.run_many wraps it.");
}

}  // namespace visforce::python
