// visforce.export_mjcf and visforce.plot: the mujoco layer's MJCF export and the report layer's
// figures, with the GIL released; visforce/_export.py checks the arguments and names them.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.hpp"
#include "visforce/io/output.hpp"
#include "visforce/config.hpp"
#include "visforce/io/run_data.hpp"
#if VISFORCE_HAS_URDF
#include "visforce/spatial/spatial_scenario.hpp"
#endif
#if VISFORCE_HAS_MUJOCO
#include "visforce/mujoco/mujoco_plant.hpp"
#if VISFORCE_HAS_URDF
#include "visforce/mujoco/mujoco_spatial_plant.hpp"
#endif
#endif
#include "visforce/report/plot.hpp"

namespace visforce::python {

namespace {

// `visforce export-mjcf`'s text of a planar or a three-dimensional scenario, written atomically to
// `path` when given.
template <class Sc>
std::string export_text(const Sc& sc, const std::optional<std::filesystem::path>& path) {
#if !VISFORCE_HAS_MUJOCO
  // The wall's contact stiffness comes from MuJoCo's compiled model (docs/building.md).
  (void)sc;
  (void)path;
  throw py::value_error("export_mjcf needs visforce built with VISFORCE_WITH_MUJOCO=ON (this build has it OFF)");
#else
  py::gil_scoped_release free;
  // Compiled by MuJoCo before it is returned or written, as `visforce export-mjcf` does.
  std::string xml = export_mjcf(sc);
  if (path) write_file_atomically(*path, xml);
  return xml;
#endif
}

}  // namespace

void bind_export(py::module_& m) {
  m.def("_export_mjcf", &export_text<Scenario>, py::arg("scenario"), py::arg("path") = py::none(),
        "The MJCF text of `visforce export-mjcf`, written atomically to `path` when given; use visforce.export_mjcf.");
#if VISFORCE_HAS_URDF
  m.def("_export_mjcf", &export_text<SpatialScenario>, py::arg("scenario"), py::arg("path") = py::none(),
        "A three-dimensional scenario's MJCF text (`visforce export-mjcf`); use visforce.export_mjcf.");
#endif

  m.def(
      "_plot",
      [](const std::vector<std::filesystem::path>& folders, const std::filesystem::path& out,
         const std::vector<std::string>& formats, const std::vector<std::string>& figures) {
        PlotOptions p;
        p.out_dir = out;
        p.formats.clear();
        for (const std::string& f : formats) {
          const FigureFormat ff = parse_figure_format(f);
          if (ff == FigureFormat::gif) throw py::value_error("formats: 'gif': only arm is animated (it always is)");
          p.formats.push_back(ff);
        }
        p.figures = figures;
        std::vector<std::filesystem::path> written;
        {
          py::gil_scoped_release free;
          // Each folder as `visforce plot` reads it: a tune, margins or sweep folder, else a run folder.
          written = plot_folders(folders, p);
        }
        std::vector<std::filesystem::path> out_files;
        for (const auto& f : written) {
          const std::string ext = f.extension().string();
          if (ext == ".png" || ext == ".svg" || ext == ".gif") out_files.push_back(f);
        }
        return out_files;
      },
      py::arg("folders"), py::arg("out"), py::arg("formats"), py::arg("figures"),
      "The figure files of `visforce plot`, drawn by the report layer's plot_runs; use visforce.plot.");

  m.def("_figure_names", &figure_names, "The figures plot_runs can draw, by name; visforce.FIGURES.");
}

}  // namespace visforce::python
