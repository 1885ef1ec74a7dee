#pragma once
// The commands of `visforce`. Each command's file registers its options on the app and returns the
// function that runs it; main() picks the one given and maps exceptions to exit statuses.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "visforce/config.hpp"
#include "visforce/sim/scenario.hpp"
#if VISFORCE_HAS_URDF
#include "visforce/spatial/spatial_scenario.hpp"
#endif

namespace visforce::cli {

// Exit statuses of every command: the table of docs/command-line.md.
inline constexpr int kOk = 0;                ///< success; for a verdict command, the claim holds
inline constexpr int kFileError = 1;         ///< a file could not be written or read (a full disk, ...)
inline constexpr int kInternal = 1;          ///< an internal error
inline constexpr int kBadInput = 2;          ///< bad input, nothing written
inline constexpr int kAssumptionBroken = 3;  ///< run: finished, but an assumption of the analysis broke
inline constexpr int kDoesNotHold = 4;       ///< certify, margins, sweep: the verdict does not hold, results written
inline constexpr int kMachineLacks = 5;      ///< the machine lacks what the scenario needs (a GL context, ffmpeg)
inline constexpr int kInterrupted = 128;     ///< + the signal: 130 SIGINT, 143 SIGTERM

/// Bad input found by a command itself (not by the scenario loader): exit 2 with this message.
struct BadInput : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Command {
  CLI::App* app;
  std::function<int()> run;
};

/// `--set KEY=VALUE`, one override per occurrence (repeatable), so that it may stand before or after
/// the scenario's path.
void add_set_option(CLI::App* app, std::vector<std::string>& sets, const std::string& example);

/// The options the commands on one scenario share: the scenario file, `--set` overrides,
/// `--dump-scenario` and `--out`.
struct ScenarioOptions {
  std::string file;
  std::vector<std::string> sets;
  std::string out_dir;
  bool dump = false;
  void add_to(CLI::App* app, bool with_out = true);
  /// `--out`, or out/<name>.
  std::filesystem::path output_dir(const std::string& name) const;
  /// With --dump-scenario: prints the resolved scenario as YAML and returns true (the command then
  /// exits 0, having written nothing).
  bool dumped(const Scenario& scenario) const;
#if VISFORCE_HAS_URDF
  /// The same for a three-dimensional scenario.
  bool dumped(const SpatialScenario& scenario) const;
#endif
};

Command add_run(CLI::App& app);
Command add_margins(CLI::App& app);
Command add_validate(CLI::App& app);
Command add_certify(CLI::App& app);
Command add_tune(CLI::App& app);
Command add_export_mjcf(CLI::App& app);
Command add_sweep(CLI::App& app);
Command add_sweep_merge(CLI::App& app);
Command add_plot(CLI::App& app);
Command add_report(CLI::App& app);
Command add_schema(CLI::App& app);
Command add_view(CLI::App& app);

}  // namespace visforce::cli
