#pragma once
// Running a sweep: its rows, in parallel, resumable from a journal, and splittable into shards
// for a cluster that sweep-merge joins again.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "visforce/sweep/sweep_spec.hpp"

namespace visforce {

/// sweep.csv's columns: index, the varied keys, status, the summary's scalar fields (and the
/// certificate's, when certify is on), message.
std::vector<std::string> sweep_columns(const SweepSpec& spec);

/// Runs run `index` on the plant its scenario names (simulation.plant) and returns its row of
/// sweep.csv (ending in a newline). Never throws: a run whose scenario is invalid has status
/// `invalid`, one that throws has status `error`, each with its message. A run the analysis layer
/// will not certify keeps its own fields, with the certificate's empty and the reason in the message.
std::string sweep_row(const SweepSpec& spec, std::size_t index);

/// The I-th of N disjoint parts of a sweep (1 <= I <= N): the runs with index % N == I - 1.
struct SweepShard {
  std::size_t index = 1;
  std::size_t count = 1;
  bool contains(std::size_t run) const { return run % count == index - 1; }
};
/// Parses "I/N"; throws std::invalid_argument naming the rule.
SweepShard parse_shard(const std::string& text);

struct SweepProgress {
  std::size_t done = 0;     ///< runs of this shard finished, including those resumed
  std::size_t total = 0;    ///< runs of this shard
  std::size_t resumed = 0;  ///< finished before this start (read back from the journal)
  double elapsed = 0;       ///< seconds since this start
  /// finished runs whose status is invalid, error or failed: the run never started, threw, or was
  /// stopped early (diverged, a non-finite value, the integrator gave up)
  std::size_t failed = 0;
};

struct SweepOptions {
  std::filesystem::path out;  ///< output folder
  unsigned threads = 0;       ///< 0: all the machine's cores
  SweepShard shard;
  /// Called after every finished run, from one thread at a time.
  std::function<void(const SweepProgress&)> progress;
};

/// Runs the sweep (or its shard) into `options.out`: every finished row is appended at once to
/// `sweep.journal`, so a sweep killed at any moment and started again with the same arguments
/// runs only what is missing; at the end `sweep.csv` (rows in run order) and `sweep.json` (what
/// sweep-merge needs) are written atomically. The output does not depend on the thread count.
/// Throws std::invalid_argument when another sweep runs in the folder (its sweep.lock is held), when
/// the folder holds another sweep's journal, or when a complete line of the journal is not a row of
/// this sweep's shard (the message names the line; nothing of such a journal is merged).
SweepProgress run_sweep(const SweepSpec& spec, const SweepOptions& options);

/// Joins the outputs of the N shards of one sweep (their folders, in any order) into `out`'s
/// sweep.csv and sweep.json, byte for byte what one unsharded run writes. Throws
/// std::invalid_argument when the folders are not the complete set of shards of one sweep.
void merge_sweeps(const std::vector<std::filesystem::path>& shards, const std::filesystem::path& out);

}  // namespace visforce
