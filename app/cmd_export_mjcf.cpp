// `visforce export-mjcf`: the scenario's plant as an MJCF model for MuJoCo's own tools.
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "visforce/config.hpp"
#include "visforce/io/output.hpp"
#include "visforce/io/scenario_file.hpp"
#include "visforce/run/availability.hpp"
#if VISFORCE_HAS_MUJOCO
#include "visforce/mujoco/mujoco_plant.hpp"
#endif

namespace visforce::cli {

Command add_export_mjcf(CLI::App& app) {
  struct Options {
    std::string file;
    std::vector<std::string> sets;
    std::string out;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("export-mjcf", "write the scenario's plant as an MJCF model (MuJoCo XML)");
  cmd->add_option("scenario", o->file, "scenario file (YAML)")->required();
  cmd->add_option("-o,--output", o->out, "output file (default: standard output)");
  cmd->add_option("--set", o->sets, "override a key, e.g. --set arm.masses[1]=2")->take_all();
  return {cmd, [o] {
            const Scenario sc = load_scenario_file(o->file, o->sets);
            // The contact's stiffness S comes from MuJoCo's compiled model (Â = body_invweight0), so
            // the command needs the mujoco layer; without it the scenario is still checked first.
            require_mujoco_layer("export-mjcf",
                                 "the model's contact stiffness is computed from MuJoCo's compiled model");
#if VISFORCE_HAS_MUJOCO
            // Compiled by MuJoCo before it is written: what is written loads.
            const std::string xml = export_mjcf(sc);
#else
            const std::string xml;  // not reached: require_mujoco_layer threw
#endif
            if (o->out.empty()) {
              std::cout << xml;
            } else {
              write_file_atomically(o->out, xml);
              std::cerr << sc.name << ": MJCF model -> " << o->out << "\n";
            }
            return kOk;
          }};
}

}  // namespace visforce::cli
