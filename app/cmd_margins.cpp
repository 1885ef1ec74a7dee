// `visforce margins`.
#include <iostream>
#include <memory>
#include <stdexcept>

#include "commands.hpp"
#include "visforce/sim/scenario.hpp"
#include "progress.hpp"
#include "visforce/core/number_text.hpp"
#include "visforce/analysis/chain_margins.hpp"
#include "visforce/analysis/margins.hpp"
#include "visforce/io/output.hpp"
#include "visforce/io/scenario_file.hpp"
#if VISFORCE_HAS_URDF
#include "visforce/analysis/spatial_margins.hpp"
#include "visforce/io/spatial_output.hpp"
#include "visforce/io/spatial_scenario_file.hpp"
#endif

namespace visforce::cli {
namespace {

std::string ms(const Margin& m, double rate) {
  if (!m.value) return "none (" + m.reason + ")";
  std::string text = format_short(*m.value * 1e3, 4) + " ms";
  if (rate > 0) text += " (" + format_short(*m.value * rate, 3) + " frames)";
  return text;
}

// margins_map.csv, margins.json and the lines on stdout, for the two-link arm's report, a chain's or
// a three-dimensional scenario's; `resolved` the scenario as --dump-scenario writes it.
template <class Sc, class Report>
int write_margins(const Sc& sc, const nlohmann::ordered_json& resolved, const std::filesystem::path& dir, const Report& r) {
  std::filesystem::create_directories(dir);
  write_file_atomically(dir / "margins_map.csv", margins_map_csv(r.map));
  write_file_atomically(dir / "margins.json", margins_json(sc, r, resolved).dump(2) + "\n");
  const Monodromy& m = r.at_operating_point;
  std::cout << sc.name << ": rho = " << format_short(m.rho) << " ("
            << (m.rho < 1 ? "locally stable" : "unstable") << "), decay rate " << format_short(m.decay_rate, 4)
            << " 1/s, period " << format_short(m.period.period, 4) << " s\n";
  if (m.self_motion > 0) {
    std::cout << "self-motion: " << m.self_motion << " eigenvalue" << (m.self_motion > 1 ? "s" : "")
              << " at 1 left out (the equilibria's manifold, |Phi V - V| = "
              << format_short(m.self_motion_residual, 2) << ")\n";
  }
  std::cout << "camera delay margin: " << ms(r.camera, sc.sensing->camera.rate)
            << "\nforce sensor delay margin: " << ms(r.force_sensor, 0)
            << "\ncontrol rate margin: "
            << (r.control_rate.value ? format_short(*r.control_rate.value) + " Hz"
                                     : "none (" + r.control_rate.reason + ")")
            << "\n";
  if (const auto& ob = r.linearisation.observer) {
    const TargetObserver filter(ob->parameters, *ob->parameters.measurement_noise);
    const SteadyStateObserver ss = steady_state_observer(filter, 1.0 / sc.sensing->camera.rate);
    std::cout << "observer (" << to_string(ob->parameters.model) << ", image " << to_string(ob->image)
              << "): steady-state gain (" << format_short(ss.gain[0], 4) << ", " << format_short(ss.gain[1], 4)
              << " 1/s, " << format_short(ss.gain[2], 4) << " 1/s^2)\n";
  }
  std::cout << "-> " << (dir / "margins.json").string() << "\n";
  return m.rho < 1 ? kOk : kDoesNotHold;
}

}  // namespace

Command add_margins(CLI::App& app) {
  auto o = std::make_shared<ScenarioOptions>();
  CLI::App* cmd = app.add_subcommand(
      "margins", "local stability of the sampled loop at its equilibrium: monodromy, delay and rate margins, map");
  o->add_to(cmd);
  cmd->footer("Example: visforce margins scenarios/camera_30hz.yaml --out out/margins\nExit status: 0 locally stable (rho < 1); 4 not (margins.json written); 2 bad input; 1 a file (docs/command-line.md)");
  return {cmd, [o] {
#if VISFORCE_HAS_URDF
            if (names_spatial_task(o->file)) {
              const SpatialScenario sc = load_spatial_scenario_file(o->file, o->sets);
              if (o->dumped(sc)) return kOk;
              const std::filesystem::path dir = o->output_dir(sc.name);
              ProgressLine line("margins: map", "cells");
              ProgressCallback progress;
              if (line.shown()) progress = [&line](const WorkProgress& p) { line.update(p.done, p.total); };
              try {
                const SpatialMarginsReport r = spatial_margins(sc, progress);
                line.finish();
                return write_margins(sc, spatial_scenario_to_json(sc), dir, r);
              } catch (const std::invalid_argument& e) {
                throw BadInput(e.what());
              }
            }
#endif
            const Scenario sc = load_scenario_file(o->file, o->sets);
            if (o->dumped(sc)) return kOk;
            const std::filesystem::path dir = o->output_dir(sc.name);
            ProgressLine line("margins: map", "cells");
            ProgressCallback progress;
            if (line.shown()) progress = [&line](const WorkProgress& p) { line.update(p.done, p.total); };
            try {
#if VISFORCE_HAS_URDF
              if (sc.urdf_arm) {
                const ChainMarginsReport r = chain_margins(sc, progress);
                line.finish();
                return write_margins(sc, scenario_to_json(sc), dir, r);
              }
#endif
              require_closed_form_arm(sc, "visforce margins");
              const MarginsReport r = margins(sc, progress);
              line.finish();
              return write_margins(sc, scenario_to_json(sc), dir, r);
            } catch (const std::invalid_argument& e) {
              throw BadInput(e.what());
            }
          }};
}

}  // namespace visforce::cli
