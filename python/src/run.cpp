// visforce.run and visforce.run_many: run_scenario with the GIL released, the samples seen through numpy views.
#include <exception>
#include <memory>
#include <mutex>
#include <optional>

#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.hpp"
#include "progress.hpp"
#include "visforce/io/output.hpp"
#include "visforce/config.hpp"
#include "visforce/io/chain_output.hpp"
#include "visforce/run/run_scenario.hpp"
#include "visforce/run/write_run.hpp"

namespace visforce::python {
namespace {

// One finished run: the scenario and the C++ result, whose samples the trajectory's arrays view. A
// URDF arm's samples hold their joints' vectors apart, so its columns are copied into `table` once.
struct RunHandle {
  Scenario scenario;
  std::shared_ptr<const RunResult> result;
  std::vector<std::string> columns;
  std::vector<std::ptrdiff_t> offsets;  // of each column's value within a LoopSample, or in `table` [bytes]
  std::shared_ptr<const std::vector<double>> table;  // a URDF arm's columns, column after column
};

// Runs `sc` (the GIL is released by the caller) and gives the samples +0 for −0, as the text has it.
RunResult run_for_python(const Scenario& sc) {
  RunResult r = run_scenario(sc);
  clear_negative_zeros(r.simulation);
  return r;
}

#if VISFORCE_HAS_URDF
// The chain's trajectory.csv as one column-major table: the values the text prints, −0 as +0.
void fill_chain_table(RunHandle& h) {
  const ChainSimulationResult& c = *h.result->chain;
  const bool sampled = c.sensing.has_value(), estimated = c.observer.has_value();
  h.columns = chain_trajectory_columns(h.scenario.urdf_arm->dof, sampled, estimated);
  const std::size_t n = c.samples.size(), m = h.columns.size();
  auto table = std::make_shared<std::vector<double>>(n * m);
  std::vector<double> row;
  for (std::size_t k = 0; k < n; ++k) {
    chain_trajectory_row(c.samples[k], row, sampled, estimated);
    for (std::size_t j = 0; j < m; ++j) (*table)[j * n + k] = row[j];
  }
  h.offsets.resize(m);
  for (std::size_t j = 0; j < m; ++j) h.offsets[j] = static_cast<std::ptrdiff_t>(j * n * sizeof(double));
  h.table = std::move(table);
}
#endif

RunHandle make_handle(const Scenario& sc, RunResult&& r) {
  RunHandle h{sc, std::make_shared<const RunResult>(std::move(r)), {}, {}, nullptr};
#if VISFORCE_HAS_URDF
  if (h.result->chain) {
    fill_chain_table(h);
    return h;
  }
#endif
  const SimulationResult& sim = h.result->simulation;
  h.columns = trajectory_columns(sim);
  h.offsets.resize(h.columns.size());
  trajectory_offsets(sim, h.offsets.data());
  return h;
}

// A view of `shape` doubles from the samples' `offset`, kept alive by `owner` (the Python run). A
// pair of a URDF arm's table is two columns, one after the other.
py::array samples_view(const RunHandle& h, const py::object& owner, std::ptrdiff_t offset, bool pair) {
  const auto& samples = h.result->simulation.samples;
  const std::size_t count = h.table ? h.result->sample_count() : samples.size();
  const auto n = static_cast<py::ssize_t>(count);
  const auto stride = static_cast<py::ssize_t>(h.table ? sizeof(double) : sizeof(LoopSample));
  const char* base = h.table ? reinterpret_cast<const char*>(h.table->data())
                             : reinterpret_cast<const char*>(samples.data());
  const char* first = count == 0 ? nullptr : base + offset;
  std::vector<py::ssize_t> shape{n}, strides{stride};
  if (pair) {
    shape.push_back(2);
    strides.push_back(static_cast<py::ssize_t>(h.table ? count * sizeof(double) : sizeof(double)));
  }
  py::array view(py::dtype::of<double>(), shape, strides, reinterpret_cast<const double*>(first), owner);
  // The samples are the run's record: no view may change them.
  view.attr("flags").attr("writeable") = false;
  return view;
}

}  // namespace

py::list events_to_python(const std::vector<Event>& events) {
  py::list out;
  for (const Event& e : events) {
    py::dict d;
    d["t"] = e.t;
    d["kind"] = to_string(e.kind);
    d["detail"] = e.detail;
    out.append(std::move(d));
  }
  return out;
}

void bind_run(py::module_& m) {
  py::class_<RunHandle>(m, "_RunResult", "The compiled half of visforce.Run; use visforce.Run's attributes.")
      .def_readonly("scenario", &RunHandle::scenario, "The scenario that ran.")
      .def_readonly("columns", &RunHandle::columns, "trajectory.csv's columns, in order.")
      .def(
          "column",
          [](const py::object& self, std::size_t i) {
            const auto& h = self.cast<const RunHandle&>();
            if (i >= h.columns.size()) throw py::index_error("column " + std::to_string(i) + " of " + std::to_string(h.columns.size()));
            return samples_view(h, self, h.offsets[i], false);
          },
          py::arg("i"), "Column i as a read-only float64 view of the run's samples, shape (samples,).")
      .def(
          "pair",
          [](const py::object& self, std::size_t i) {
            const auto& h = self.cast<const RunHandle&>();
            // Two elements of one vector: adjacent in a LoopSample; in a URDF arm's table any two
            // neighbouring columns (visforce.Run asks for the vectors' own).
            const bool adjacent = i + 1 < h.columns.size() &&
                                  (h.table || h.offsets[i + 1] == h.offsets[i] + static_cast<std::ptrdiff_t>(sizeof(double)));
            if (!adjacent) {
              throw py::value_error("columns " + std::to_string(i) + " and " + std::to_string(i + 1) +
                                    " are not the two elements of one vector");
            }
            return samples_view(h, self, h.offsets[i], true);
          },
          py::arg("i"), "Columns i and i + 1, the elements of one vector, as a read-only (samples, 2) view.")
      .def_property_readonly(
          "status", [](const RunHandle& h) { return to_string(h.result->status()); }, "The run's status.")
      .def_property_readonly(
          "summary", [](const RunHandle& h) { return to_python(h.result->summary); }, "summary.json's content.")
      .def_property_readonly(
          "events", [](const RunHandle& h) { return events_to_python(h.result->events()); }, "The run's events.")
      .def_property_readonly(
          "steps", [](const RunHandle& h) { return h.result->steps(); }, "Accepted integrator steps.")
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
          r.emplace(run_for_python(sc));
        }
        return make_handle(sc, std::move(*r));
      },
      py::arg("scenario"), "run_scenario with the GIL released; visforce.run wraps it.");

  m.def(
      "_run_many",
      [](const std::vector<Scenario>& scenarios, unsigned threads, const py::object& progress) {
        std::vector<std::optional<RunResult>> results(scenarios.size());
        std::vector<std::exception_ptr> errors(scenarios.size());
        PythonProgress told(progress);
        std::mutex told_mutex;  // one call at a time, with the count in order
        std::size_t finished = 0;
        {
          py::gil_scoped_release free;
          // Each run is independent and deterministic, so the results do not depend on the thread count.
          tbb::task_arena arena(threads == 0 ? tbb::task_arena::automatic : static_cast<int>(threads));
          arena.execute([&] {
            tbb::parallel_for(std::size_t{0}, scenarios.size(), [&](std::size_t i) {
              try {
                results[i].emplace(run_for_python(scenarios[i]));
              } catch (...) {
                errors[i] = std::current_exception();
              }
              if (told.given()) {
                const std::lock_guard lock(told_mutex);
                told(++finished, scenarios.size());
              }
            });
          });
        }
        told.raise_if_failed();
        // The first failure in input order, after every run has finished.
        for (const auto& e : errors) {
          if (e) std::rethrow_exception(e);
        }
        py::list out;
        for (std::size_t i = 0; i < scenarios.size(); ++i) out.append(make_handle(scenarios[i], std::move(*results[i])));
        return out;
      },
      py::arg("scenarios"), py::arg("threads") = 0, py::arg("progress") = py::none(),
      "run_scenario of each, in parallel on `threads` threads (0: every core); visforce.run_many wraps it.");
}

}  // namespace visforce::python
