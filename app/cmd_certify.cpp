// `visforce certify`.
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "visforce/analysis/certify.hpp"
#include "visforce/analysis/gamma_map.hpp"
#include "visforce/io/output.hpp"
#include "visforce/io/scenario_file.hpp"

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
            // γ_min(q) over the region, for each loop
            write_file_atomically(dir / "gamma_map_known.csv", gamma_map_csv(sc, TargetVelocity::known));
            write_file_atomically(dir / "gamma_map_unknown.csv", gamma_map_csv(sc, TargetVelocity::unknown));
            std::cout << certificate_table(c) << "-> " << (dir / "certificate.json").string() << "\n";
            return kOk;
          }};
}

}  // namespace visforce::cli
