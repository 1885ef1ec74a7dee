// `visforce export-mjcf`: the scenario's plant as an MJCF model for MuJoCo's own tools.
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "visforce/sim/scenario.hpp"
#include "visforce/config.hpp"
#include "visforce/io/output.hpp"
#include "visforce/io/scenario_file.hpp"
#include "visforce/run/availability.hpp"
#if VISFORCE_HAS_URDF
#include "visforce/io/spatial_output.hpp"
#include "visforce/io/spatial_scenario_file.hpp"
#endif
#if VISFORCE_HAS_MUJOCO
#include "visforce/mujoco/mujoco_plant.hpp"
#if VISFORCE_HAS_URDF
#include "visforce/mujoco/mujoco_spatial_plant.hpp"
#endif
#endif

namespace visforce::cli {

Command add_export_mjcf(CLI::App& app) {
  struct Options : ScenarioOptions {
    std::string old_output;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("export-mjcf", "write the scenario's plant as an MJCF model (MuJoCo XML)");
  o->add_to(cmd, false);
  cmd->footer("Example: visforce export-mjcf scenarios/paper_l2_gain_a.yaml --out out/model\nExit status: 0 written; 2 bad input; 1 a file (docs/command-line.md)");
  cmd->add_option("--out", o->out_dir, "output folder: writes <folder>/<scenario name>.xml (default out/<scenario name>); - for standard output")
      ->type_name("DIR");
  // The spelling before --out: refused with the way out, not as an unknown option.
  cmd->add_option("-o,--output", o->old_output)->group("");
  return {cmd, [o] {
            if (!o->old_output.empty()) {
              throw BadInput("-o/--output = " + o->old_output +
                             ": renamed; use --out FOLDER (writes FOLDER/<scenario name>.xml) or --out - (standard output)");
            }
            // The contact's stiffness S comes from MuJoCo's compiled model (Â = body_invweight0), so
            // the command needs the mujoco layer; without it the scenario is still checked first.
            const auto need_mujoco = [] {
              require_mujoco_layer("export-mjcf",
                                   "the model's contact stiffness is computed from MuJoCo's compiled model");
            };
            std::string name, xml;
#if VISFORCE_HAS_URDF
            if (names_spatial_task(o->file)) {
              const SpatialScenario sc = load_spatial_scenario_file(o->file, o->sets);
              if (o->dumped(sc)) return kOk;
              need_mujoco();
              name = sc.name;
#if VISFORCE_HAS_MUJOCO
              xml = export_mjcf(sc);
#endif
            }
#endif
            if (name.empty()) {
              const Scenario sc = load_scenario_file(o->file, o->sets);
              if (o->dumped(sc)) return kOk;
              need_mujoco();
              name = sc.name;
#if VISFORCE_HAS_MUJOCO
              // Compiled by MuJoCo before it is written: what is written loads.
              xml = export_mjcf(sc);
#endif
            }
            if (o->out_dir == "-") {
              std::cout << xml;
            } else {
              const std::filesystem::path dir = o->output_dir(name);
              const std::filesystem::path file = dir / (name + ".xml");
              std::filesystem::create_directories(dir);
              write_file_atomically(file, xml);
              std::cerr << name << ": MJCF model -> " << file.string() << "\n";
            }
            return kOk;
          }};
}

}  // namespace visforce::cli
