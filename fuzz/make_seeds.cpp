// Writes the generated seeds of fuzz/corpus/ (scripts/fuzz.sh seeds): run folders of short runs
// (run_folder: summary.json and trajectory.csv as `visforce run` writes them, one with camera.csv
// and certificate.json) and journals of sweeps/gain_a_robustness.yaml (journal: rows as
// `visforce sweep` appends them). The other targets' seeds are the repository's files.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "sweep/columns.hpp"
#include "sweep/draws.hpp"
#include "sweep/text.hpp"
#include "visforce/io/output.hpp"
#include "visforce/io/scenario_file.hpp"
#include "visforce/sim/closed_loop.hpp"
#include "visforce/sim/scenario.hpp"
#include "visforce/sim/sampled_simulation.hpp"
#include "visforce/sweep/sweep_run.hpp"
#include "visforce/sweep/sweep_spec.hpp"

namespace fs = std::filesystem;
using namespace visforce;

namespace {

const fs::path kSource = VISFORCE_SOURCE_DIR;

void write(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  std::cout << path.string() << ": " << text.size() << " bytes\n";
}

struct Run {
  std::string summary, trajectory;
  std::size_t events = 0;
  nlohmann::ordered_json summary_json;
};

// A run of 50 ms sampled at 100 Hz: a few rows of every column.
Run short_run(const std::string& scenario, std::vector<std::string> sets) {
  sets.push_back("simulation.duration=0.05");
  sets.push_back("simulation.output_rate=100");
  const Scenario sc = load_scenario_file((kSource / "scenarios" / scenario).string(), sets);
  const ClosedLoop loop = make_closed_loop(sc);
  const SimulationResult r = simulate(sc, loop);
  Run run;
  run.summary_json = run_summary(sc, loop, r);
  run.summary = run.summary_json.dump(2) + "\n";
  run.trajectory = trajectory_csv(r);
  run.events = r.events.size();
  return run;
}

}  // namespace

int main(int argc, char** argv) {
  const fs::path corpus = argc > 1 ? fs::path(argv[1]) : kSource / "fuzz" / "corpus";
  fs::create_directories(corpus / "run_folder");
  fs::create_directories(corpus / "journal");
  const struct {
    const char* name;
    const char* scenario;
    std::vector<std::string> sets;
  } runs[] = {{"paper_stability", "paper_stability.yaml", {}},
              {"camera_30hz", "camera_30hz.yaml", {}},
              {"observer_30hz", "observer_30hz.yaml", {}},
              {"unknown_sine", "paper_l2_gain_a.yaml", {"controller.target_velocity=unknown", "target={motion: sine, position: [0.3, 0.3], amplitude: [0, 0.05], frequency: 0.5}"}}};
  for (const auto& r : runs) {
    const Run run = short_run(r.scenario, r.sets);
    write(corpus / "run_folder" / r.name, "--- summary.json\n" + run.summary + "--- trajectory.csv\n" + run.trajectory);
  }
  // camera.csv and certificate.json as their writers' headers and a row or two.
  {
    const Run run = short_run("camera_30hz.yaml", {});
    write(corpus / "run_folder" / "with_camera_and_certificate",
          "--- summary.json\n" + run.summary + "--- trajectory.csv\n" + run.trajectory + "--- camera.csv\n" +
              kCameraCsvHeader + "\n0,0,1,0,320.5,240.25,80,0.5,0.25,0.5,0.25,1.57,-1.57,0.3,0.3\n" +
              "1,0.033,0,0,,,0,,,0.5,0.26,1.57,-1.57,0.3,0.31\n" +
              "--- certificate.json\n{\"known\": {\"certified\": true, \"trajectory\": {\"gamma_min\": 4.1}}}\n");
  }

  // Journals of sweeps/gain_a_robustness.yaml: rows only (the fuzz target adds its shard's header).
  const SweepSpec spec = load_sweep_file((kSource / "sweeps" / "gain_a_robustness.yaml").string());
  const Run run = short_run("paper_l2_gain_a.yaml", {});
  const auto row = [&](std::size_t index, const std::string& status) {
    std::string out = std::to_string(index);
    for (const auto& v : sweep_run_values(spec, index)) {
      out += ',';
      sweep_detail::append_field(out, v);
    }
    out += "," + status;
    if (status == "ok") {
      sweep_detail::append_summary(out, run.summary_json, run.events);
    } else {
      out += std::string(sweep_detail::result_columns(spec), ',');
    }
    out += ',';
    sweep_detail::append_field(out, status == "ok" ? "" : "arm.masses[0] = -0.1: must be > 0, \"quoted\"");
    return out + "\n";
  };
  write(corpus / "journal" / "rows_1of1", row(0, "ok") + row(1, "ok") + row(2, "invalid"));
  write(corpus / "journal" / "cut_short_1of1", row(3, "ok") + row(4, "ok").substr(0, 40));
  write(corpus / "journal" / "rows_2of3",
        "# visforce sweep journal " + spec.identity + " shard 2/3 runs " + std::to_string(spec.run_count()) + "\n" +
            row(1, "ok") + row(4, "invalid"));
  return 0;
}
