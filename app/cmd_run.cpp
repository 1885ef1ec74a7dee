// `visforce run` and `visforce validate`.
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "visforce/io/output.hpp"
#include "visforce/io/scenario_file.hpp"
#include "visforce/run/run_scenario.hpp"
#include "visforce/vision/camera_video.hpp"

namespace visforce::cli {

Command add_run(CLI::App& app) {
  struct Options : ScenarioOptions {
    bool dump = false;
    bool save_frames = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "run", "simulate a scenario, write trajectory.csv and summary.json (a rendered camera: camera.csv, camera.mp4, "
             "camera.gif)");
  o->add_to(cmd);
  cmd->add_flag("--dump-scenario", o->dump, "print the resolved scenario as YAML and exit");
  cmd->add_flag("--save-frames", o->save_frames,
                "camera.source: rendered: also write every annotated frame as camera/frame_NNNN.png");
  return {cmd, [o] {
            const Scenario sc = load_scenario_file(o->file, o->sets);
            if (o->dump) {
              std::cout << scenario_to_yaml(sc);
              return kOk;
            }
            const std::filesystem::path dir = o->output_dir(sc.name);
            const RunResult run = run_scenario(sc);
            const SimulationResult& r = run.simulation;
            const bool new_dir = !std::filesystem::exists(dir);
            std::filesystem::create_directories(dir);
            // The video first and summary.json last: a folder with summary.json holds every file whole.
            if (sc.vision.source == CameraSource::rendered) {
              try {
                if (!r.camera_frames.empty()) write_camera_video(sc, r.camera_frames, dir, o->save_frames);
              } catch (...) {
                // Nothing of this run is left: the folder too when this run made it.
                std::error_code ec;
                if (new_dir) std::filesystem::remove_all(dir, ec);
                throw;
              }
              write_camera_csv(dir / "camera.csv", r.camera_frames);
            }
            write_trajectory_csv(dir / "trajectory.csv", r);
            write_file_atomically(dir / "summary.json", run.summary.dump(2) + "\n");
            for (const auto& e : r.events) {
              std::cerr << "event at t = " << e.t << " s: " << to_string(e.kind) << ": " << e.detail << "\n";
            }
            std::cerr << sc.name << ": " << to_string(r.status) << ", " << r.samples.size() << " samples, "
                      << r.steps << " steps -> " << dir.string() << "\n";
            return r.status == RunStatus::ok ? kOk : kAssumptionBroken;
          }};
}

Command add_validate(CLI::App& app) {
  auto o = std::make_shared<ScenarioOptions>();
  CLI::App* cmd = app.add_subcommand("validate", "check a scenario file, write nothing");
  o->add_to(cmd, false);
  return {cmd, [o] {
            const Scenario sc = load_scenario_file(o->file, o->sets);
            std::cout << o->file << ": valid (" << sc.name << ")\n";
            return kOk;
          }};
}

}  // namespace visforce::cli
