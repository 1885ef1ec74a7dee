// `visforce run` and `visforce validate`.
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "visforce/core/number_text.hpp"
#include "visforce/io/scenario_file.hpp"
#include "visforce/run/run_scenario.hpp"
#include "visforce/run/write_run.hpp"
#if VISFORCE_HAS_URDF
#include "visforce/io/spatial_output.hpp"
#include "visforce/io/spatial_scenario_file.hpp"
#include "visforce/run/run_spatial.hpp"
#endif

namespace visforce::cli {
namespace {

#if VISFORCE_HAS_URDF
// A three-dimensional scenario (task: {space: spatial}): its loop on the plant it names.
int run_spatial(const ScenarioOptions& o, bool save_frames) {
  const SpatialScenario sc = load_spatial_scenario_file(o.file, o.sets);
  if (o.dumped(sc)) return kOk;
  const std::filesystem::path dir = o.output_dir(sc.name);
  const SpatialClosedLoop loop = make_spatial_loop(sc);
  const SpatialRunResult result = run_spatial_scenario(sc, loop);
  const SpatialSimulationResult& run = result.simulation;
  write_spatial_run_folder(sc, loop, result, dir, save_frames);
  for (const auto& e : run.events) {
    std::cerr << "event at t = " << format_short(e.t) << " s: " << to_string(e.kind) << ": " << e.detail << "\n";
  }
  std::cerr << sc.name << ": " << to_string(run.status) << ", " << run.samples.size() << " samples, " << run.steps
            << " steps -> " << dir.string() << "\n";
  return run.status == RunStatus::ok ? kOk : kAssumptionBroken;
}
#endif

}  // namespace

Command add_run(CLI::App& app) {
  struct Options : ScenarioOptions {
    bool save_frames = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "run", "simulate a scenario, write trajectory.csv and summary.json (a rendered camera: camera.csv, camera.mp4, "
             "camera.gif)");
  o->add_to(cmd);
  cmd->footer("Example: visforce run scenarios/paper_stability.yaml --set simulation.duration=5 --out out/stability\nExit status: 0 ok; 3 an assumption of the analysis broke (results written); 2 bad input; 1 a file; 5 no GL context or ffmpeg (docs/command-line.md)");
  cmd->add_flag("--save-frames", o->save_frames,
                "camera.source: rendered: also write every annotated frame as camera/frame_NNNN.png");
  return {cmd, [o] {
#if VISFORCE_HAS_URDF
            if (names_spatial_task(o->file)) return run_spatial(*o, o->save_frames);
#endif
            const Scenario sc = load_scenario_file(o->file, o->sets);
            if (o->dumped(sc)) return kOk;
            const std::filesystem::path dir = o->output_dir(sc.name);
            const RunResult run = run_scenario(sc);
            write_run(sc, run, dir, o->save_frames);
            for (const auto& e : run.events()) {
              std::cerr << "event at t = " << format_short(e.t) << " s: " << to_string(e.kind) << ": " << e.detail << "\n";
            }
            std::cerr << sc.name << ": " << to_string(run.status()) << ", " << run.sample_count() << " samples, "
                      << run.steps() << " steps -> " << dir.string() << "\n";
            return run.status() == RunStatus::ok ? kOk : kAssumptionBroken;
          }};
}

Command add_validate(CLI::App& app) {
  auto o = std::make_shared<ScenarioOptions>();
  CLI::App* cmd = app.add_subcommand("validate", "check a scenario file, write nothing");
  o->add_to(cmd, false);
  cmd->footer("Example: visforce validate scenarios/paper_l2_gain_a.yaml --set controller.K_p=[5,2.5]\nExit status: 0 valid; 2 not (every problem named) (docs/command-line.md)");
  return {cmd, [o] {
#if VISFORCE_HAS_URDF
            if (names_spatial_task(o->file)) {
              const SpatialScenario sc = load_spatial_scenario_file(o->file, o->sets);
              if (o->dumped(sc)) return kOk;
              std::cout << o->file << ": valid (" << sc.name << ", three-dimensional)\n";
              return kOk;
            }
#endif
            const Scenario sc = load_scenario_file(o->file, o->sets);
            if (o->dumped(sc)) return kOk;
            std::cout << o->file << ": valid (" << sc.name << ")\n";
            return kOk;
          }};
}

}  // namespace visforce::cli
