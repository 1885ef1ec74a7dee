// `visforce margins`.
#include <cstdio>
#include <iostream>
#include <memory>
#include <stdexcept>

#include "commands.hpp"
#include "visforce/analysis/margins.hpp"
#include "visforce/io/output.hpp"
#include "visforce/io/scenario_file.hpp"

namespace visforce::cli {
namespace {

std::string ms(const Margin& m, double rate) {
  if (!m.value) return "none (" + m.reason + ")";
  char text[96];
  if (rate > 0) {
    std::snprintf(text, sizeof text, "%.4g ms (%.3g frames)", *m.value * 1e3, *m.value * rate);
  } else {
    std::snprintf(text, sizeof text, "%.4g ms", *m.value * 1e3);
  }
  return text;
}

}  // namespace

Command add_margins(CLI::App& app) {
  auto o = std::make_shared<ScenarioOptions>();
  CLI::App* cmd = app.add_subcommand(
      "margins", "local stability of the sampled loop at its equilibrium: monodromy, delay and rate margins, map");
  o->add_to(cmd);
  return {cmd, [o] {
            const Scenario sc = load_scenario_file(o->file, o->sets);
            if (o->dumped(sc)) return kOk;
            const std::filesystem::path dir = o->output_dir(sc.name);
            MarginsReport r;
            try {
              r = margins(sc);
            } catch (const std::invalid_argument& e) {
              throw BadInput(e.what());
            }
            std::filesystem::create_directories(dir);
            write_file_atomically(dir / "margins_map.csv", margins_map_csv(r.map));
            write_file_atomically(dir / "margins.json", margins_json(sc, r, scenario_to_json(sc)).dump(2) + "\n");
            const Monodromy& m = r.at_operating_point;
            char line[160];
            std::snprintf(line, sizeof line, "rho = %.6g (%s), decay rate %.4g 1/s, period %.4g s\n", m.rho,
                          m.rho < 1 ? "locally stable" : "unstable", m.decay_rate, m.period.period);
            std::cout << sc.name << ": " << line << "camera delay margin: " << ms(r.camera, sc.sensing->camera.rate)
                      << "\nforce sensor delay margin: " << ms(r.force_sensor, 0)
                      << "\ncontrol rate margin: "
                      << (r.control_rate.value ? std::to_string(static_cast<long long>(*r.control_rate.value)) + " Hz"
                                               : "none (" + r.control_rate.reason + ")")
                      << "\n";
            if (const auto& ob = r.linearisation.observer) {
              const TargetObserver filter(ob->parameters, *ob->parameters.measurement_noise);
              const SteadyStateObserver ss = steady_state_observer(filter, 1.0 / sc.sensing->camera.rate);
              std::snprintf(line, sizeof line, "observer (%s, image %s): steady-state gain (%.4g, %.4g 1/s, %.4g 1/s^2)\n",
                            to_string(ob->parameters.model), to_string(ob->image), ss.gain[0], ss.gain[1], ss.gain[2]);
              std::cout << line;
            }
            std::cout << "-> " << (dir / "margins.json").string() << "\n";
            return m.rho < 1 ? kOk : kDoesNotHold;
          }};
}

}  // namespace visforce::cli
