#pragma once
// A sweep file: one base scenario with some keys varied over a grid and/or drawn at random, and
// the values each of its runs takes.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "visforce/sim/scenario.hpp"

namespace visforce {

/// A key varied over a list of values: every combination of the grid keys is run.
struct SweepGridKey {
  std::string key;                  ///< a scenario key path, as for `run --set` (arm.masses[0])
  std::vector<std::string> values;  ///< each value as YAML text, e.g. "[80, 40]"
};

enum class SweepDistribution { uniform, normal, log_uniform };

/// A key drawn once per run from a distribution: uniform [a, b), normal (mean a, standard
/// deviation b) or log-uniform on [a, b) with 0 < a.
struct SweepRandomKey {
  std::string key;
  SweepDistribution distribution = SweepDistribution::uniform;
  double a = 0, b = 0;
};

/// A validated sweep file.
struct SweepSpec {
  std::filesystem::path file;  ///< the sweep file
  std::filesystem::path base;  ///< the base scenario, resolved against the sweep file's folder
  std::string base_text;       ///< the base scenario's YAML, read once, its own bases merged in
  std::uint64_t seed = 0;
  std::vector<SweepGridKey> grid;      ///< in file order; the last one varies fastest
  std::vector<SweepRandomKey> random;  ///< in file order
  std::size_t runs_per_point = 1;      ///< random draws per grid point
  bool certify = false;                ///< add the certificate's scalars (no worst-case search)
  /// Overrides applied before the varied keys: a list the base leaves at its default, from the
  /// resolved base, when one of its elements is varied (e.g. arm.masses=[1, 1] for arm.masses[0]).
  std::vector<std::string> fills;
  std::string identity;                ///< a hash of the sweep file and the base scenario
  /// The base's arm: 0 for the closed-form two-link arm, else the joints of its arm.urdf. Every run
  /// has the same arm: the columns (one per joint) depend on it.
  int urdf_dof = 0;

  std::size_t grid_points() const;
  /// Runs in the whole sweep: grid points × runs_per_point. Run i is grid point i / runs_per_point.
  std::size_t run_count() const;
};

/// Reads and validates a sweep file: its keys, the base scenario, every grid value and every grid
/// point (with each random key at the middle of its distribution), and the distributions. Throws
/// ScenarioError listing every problem, before anything runs.
SweepSpec load_sweep_file(const std::string& path);

/// A run's scenario: the base's text with `overrides`, a relative arm.urdf resolved against the base
/// scenario's folder (as `visforce run` of the base resolves it). Throws ScenarioError.
Scenario load_sweep_scenario(const SweepSpec& spec, const std::vector<std::string>& overrides);

/// The values of run `index` (grid keys, then random keys, each as YAML text), as applied to the
/// base scenario. A random key's value depends only on the sweep's seed and the run's index.
std::vector<std::string> sweep_run_values(const SweepSpec& spec, std::size_t index);

/// Uniform on [0, 1) from the run's own generator: std::mt19937_64 seeded through std::seed_seq
/// from (seed, index), both of which the C++ standard specifies exactly; the distributions are
/// computed here from its bits, so the draws do not depend on the standard library.
class SweepRandom {
 public:
  SweepRandom(std::uint64_t seed, std::uint64_t index);
  double uniform01();
  double draw(SweepDistribution distribution, double a, double b);

 private:
  std::mt19937_64 generator_;
};

}  // namespace visforce
