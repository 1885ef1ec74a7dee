// `visforce sweep` and `visforce sweep-merge`.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "progress.hpp"
#include "visforce/core/number_text.hpp"
#include "visforce/sweep/sweep.hpp"

namespace visforce::cli {
namespace {

std::string duration_text(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = std::lround(seconds);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  return buf;
}

// Runs done, rate and time left, on the progress line.
std::string rate_and_time_left(const SweepProgress& p) {
  const double ran = static_cast<double>(p.done - p.resumed);
  const double rate = p.elapsed > 0 ? ran / p.elapsed : 0.0;
  const double left = rate > 0 ? static_cast<double>(p.total - p.done) / rate : NAN;
  return ", " + format_short(rate, 3) + " runs/s, " + duration_text(left) + " left";
}

// The sweep file's name (its stem) that a shard's sweep.json records; "sweep-merge" when the shard
// has none to read (merge_sweeps then says what is wrong with it).
std::string sweep_name(const std::filesystem::path& shard) {
  std::ifstream in(shard / "sweep.json");
  const nlohmann::json meta = nlohmann::json::parse(in, nullptr, false);
  if (meta.is_object() && meta.contains("sweep") && meta["sweep"].is_string()) {
    const std::string stem = std::filesystem::path(meta["sweep"].get<std::string>()).stem().string();
    if (!stem.empty()) return stem;
  }
  return "sweep-merge";
}

}  // namespace

Command add_sweep(CLI::App& app) {
  struct Options {
    std::string file, out, shard;
    unsigned threads = 0;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("sweep", "run a base scenario over a grid and/or random draws of its keys");
  cmd->add_option("sweep", o->file, "sweep file (YAML)")->required();
  cmd->add_option("--out", o->out, "output folder (default out/<sweep name>, the sweep file's name without .yaml)")
      ->type_name("DIR");
  cmd->add_option("--threads", o->threads, "worker threads (default: every core)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--shard", o->shard, "run only the I-th of N disjoint parts, e.g. --shard 2/3");
  cmd->footer("Example: visforce sweep sweeps/camera_rate_latency.yaml --threads 4 --out out/camera_rate_latency\n"
              "Exit status: 0 every row ran; 4 some rows failed (every row written); 2 bad input; 1 a file "
              "(docs/command-line.md)");
  return {cmd, [o] {
            const SweepShard shard = o->shard.empty() ? SweepShard{} : parse_shard(o->shard);
            const SweepSpec spec = load_sweep_file(o->file);
            SweepOptions so;
            so.out = o->out.empty() ? std::filesystem::path("out") / std::filesystem::path(o->file).stem()
                                    : std::filesystem::path(o->out);
            so.threads = o->threads;
            so.shard = shard;
            std::size_t mine = 0;
            for (std::size_t i = 0; i < spec.run_count(); ++i) mine += shard.contains(i) ? 1 : 0;
            std::cout << spec.run_count() << " runs (" << spec.grid_points() << " grid points x "
                      << spec.runs_per_point << " per point)";
            if (shard.count > 1) std::cout << "; shard " << shard.index << "/" << shard.count << ": " << mine << " runs";
            std::cout << " -> " << so.out.string() << std::endl;
            ProgressLine line("sweep", "runs");
            if (line.shown()) so.progress = [&line](const SweepProgress& p) { line.update(p.done, p.total, rate_and_time_left(p)); };
            const SweepProgress p = run_sweep(spec, so);
            line.finish();
            std::cout << p.done << " runs in sweep.csv (" << p.resumed << " resumed from the journal, "
                      << p.done - p.resumed << " run in " << format_short(p.elapsed, 3) << " s)" << std::endl;
            if (p.failed > 0) {
              std::cerr << p.failed << " of " << p.done << " rows failed (status invalid, error or failed in "
                        << (so.out / "sweep.csv").string() << ")\n";
              return kDoesNotHold;
            }
            return kOk;
          }};
}

Command add_sweep_merge(CLI::App& app) {
  struct Options {
    std::vector<std::string> dirs;
    std::string out;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("sweep-merge", "join the shards of a sweep into one sweep.csv");
  cmd->add_option("dirs", o->dirs, "the shards' output folders")->required();
  cmd->footer("Example: visforce sweep-merge out/robust/part-* --out out/robust\n"
              "Exit status: 0 merged; 2 not the complete set of one sweep's shards; 1 a file (docs/command-line.md)");
  cmd->add_option("--out", o->out,
                  "where to write sweep.csv and sweep.json (default out/<sweep name>, as visforce sweep; the name is "
                  "the sweep file's, from the first shard's sweep.json)")
      ->type_name("DIR");
  return {cmd, [o] {
            std::vector<std::filesystem::path> dirs(o->dirs.begin(), o->dirs.end());
            const std::filesystem::path out = o->out.empty() ? std::filesystem::path("out") / sweep_name(dirs.front())
                                                             : std::filesystem::path(o->out);
            merge_sweeps(dirs, out);
            std::cout << "merged " << dirs.size() << " shards -> " << (out / "sweep.csv").string() << std::endl;
            return kOk;
          }};
}

}  // namespace visforce::cli
