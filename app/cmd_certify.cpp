// `visforce certify`.
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "visforce/certify.hpp"
#include "visforce/gamma_map.hpp"
#include "visforce/output.hpp"

namespace visforce::cli {

Command add_certify(CLI::App& app) {
  struct Options : ScenarioOptions {
    bool no_worst_case = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("certify", "certify Theorems 1 and 2 for both loops, write certificate.json");
  o->add_to(cmd);
  cmd->add_flag("--no-worst-case", o->no_worst_case, "skip the worst-case search");
  return {cmd, [o] {
            const Scenario sc = load_scenario_file(o->file, o->sets);
            const std::filesystem::path dir = o->output_dir(sc.name);
            const Certificate c = certify(sc, !o->no_worst_case);
            std::filesystem::create_directories(dir);
            write_file_atomically(dir / "certificate.json", certificate_json(c).dump(2) + "\n");
            write_gamma_maps(sc, dir);  // gamma_map_known.csv, gamma_map_unknown.csv: γ_min(q) over the region
            std::cout << certificate_table(c) << "-> " << (dir / "certificate.json").string() << "\n";
            return kOk;
          }};
}

}  // namespace visforce::cli
