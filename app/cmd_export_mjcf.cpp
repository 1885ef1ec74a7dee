// `visforce export-mjcf`: the scenario's plant as an MJCF model for MuJoCo's own tools.
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "visforce/mujoco/mujoco_plant.hpp"
#include "visforce/io/output.hpp"
#include "visforce/io/scenario_file.hpp"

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
  add_set_option(cmd, o->sets, "arm.masses[1]=2");
  return {cmd, [o] {
            const Scenario sc = load_scenario_file(o->file, o->sets);
            // Compiled by MuJoCo before it is written: what is written loads.
            const std::string xml = export_mjcf(sc);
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
