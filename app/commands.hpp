#pragma once
// The commands of `visforce`. Each command's file registers its options on the app and returns the
// function that runs it; main() picks the one given and maps exceptions to exit statuses.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace visforce::cli {

// Exit statuses of every command.
inline constexpr int kOk = 0;
inline constexpr int kInternal = 1;
inline constexpr int kFileError = 1;  ///< a file could not be written or read (a full disk, ...)
inline constexpr int kBadInput = 2;
inline constexpr int kAssumptionBroken = 3;

/// Bad input found by a command itself (not by the scenario loader): exit 2 with this message.
struct BadInput : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Command {
  CLI::App* app;
  std::function<int()> run;
};

/// The options most commands share: the scenario file, `--set` overrides and `--out`.
struct ScenarioOptions {
  std::string file;
  std::vector<std::string> sets;
  std::string out_dir;
  void add_to(CLI::App* app, bool with_out = true);
  /// `--out`, or out/<name>.
  std::filesystem::path output_dir(const std::string& name) const;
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

}  // namespace visforce::cli
