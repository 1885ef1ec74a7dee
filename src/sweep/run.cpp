// Running a sweep: one row per run, in parallel, into the journal, then sweep.csv and sweep.json.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <map>
#include <mutex>
#include <optional>
#include <stdexcept>

#include <nlohmann/json.hpp>
#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include "core/format.hpp"
#include "core/tsan.hpp"
#include "sweep/columns.hpp"
#include "sweep/draws.hpp"
#include "sweep/journal.hpp"
#include "sweep/lock.hpp"
#include "sweep/text.hpp"
#include "visforce/analysis/certify.hpp"
#include "visforce/config.hpp"
#include "visforce/io/output.hpp"
#include "visforce/io/scenario_file.hpp"
#include "visforce/run/run_scenario.hpp"
#include "visforce/sweep/sweep_run.hpp"

namespace visforce {
namespace fs = std::filesystem;
namespace {

using namespace sweep_detail;

void append_message(std::string& message, const std::string& part) {
  if (!message.empty()) message += "; ";
  message += part;
}

nlohmann::ordered_json sweep_meta(const SweepSpec& spec, const SweepShard& shard, std::size_t rows) {
  return {{"identity", spec.identity},
          {"sweep", spec.file.string()},
          {"base", spec.base.string()},
          {"runs", spec.run_count()},
          {"shard", {shard.index, shard.count}},
          {"rows", rows},
          {"columns", sweep_columns(spec)}};
}

// A row whose run did not reach its end: SweepProgress::failed counts it.
bool row_failed(std::string_view row, std::size_t status_column) {
  const std::string_view status = csv_field(row, status_column);
  return status == "invalid" || status == "error" || status == to_string(RunStatus::failed);
}

}  // namespace

std::string sweep_row(const SweepSpec& spec, std::size_t index) {
  std::string row = std::to_string(index);
  const std::vector<std::string> values = sweep_run_values(spec, index);
  for (const auto& v : values) {
    row += ',';
    append_field(row, v);
  }
  std::string status, message, results;
  try {
    const Scenario sc = load_sweep_scenario(spec, overrides_for(spec, values));
    const RunResult run = run_scenario(sc);
    status = to_string(run.status());
    append_summary(results, spec, run.summary, run.events().size());
    for (const Event& e : run.events()) {
      append_message(message, "t = " + format_exact(e.t) + " s: " + to_string(e.kind) + ": " + e.detail);
    }
    if (spec.certify) {
      try {
        // The sweep's columns are the known and unknown loops'; the estimated loop's run is skipped.
        if (sc.urdf_arm) {
#if VISFORCE_HAS_URDF
          ChainCertifyOptions co;
          co.estimated = false;
          const ChainCertificate c = certify_chain(sc, co);
          append_certificate(results, c.known);
          append_certificate(results, c.unknown);
#endif
        } else {
          CertifyOptions co;
          co.worst_case = false;
          co.estimated = false;
          const Certificate c = certify(sc, co);
          append_certificate(results, c.known);
          append_certificate(results, c.unknown);
        }
      } catch (const std::invalid_argument& e) {
        // The analysis layer refuses a scenario its certificate does not hold for (one on the
        // MuJoCo plant): the run's own fields stay, the certificate's are empty.
        results += std::string(certificate_columns(spec), ',');
        append_message(message, std::string("not certified: ") + e.what());
      }
    }
  } catch (const ScenarioError& e) {
    status = "invalid";
    results.clear();
    for (const auto& p : e.problems()) append_message(message, p);
  } catch (const std::exception& e) {
    status = "error";
    results.clear();
    message = e.what();
  }
  row += ',';
  row += status;
  if (results.empty()) results = std::string(result_columns(spec), ',');
  row += results;
  row += ',';
  append_field(row, message);
  row += '\n';
  return row;
}

SweepProgress run_sweep(const SweepSpec& spec, const SweepOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  fs::create_directories(o.out);
  const FolderLock folder_lock(o.out);  // before the journal: a second sweep on the folder reads nothing
  std::map<std::size_t, std::string> done;
  Journal journal = Journal::open(o.out / "sweep.journal", spec, o.shard, done);

  std::vector<std::size_t> pending;
  std::size_t total = 0;
  for (std::size_t i = 0; i < spec.run_count(); ++i) {
    if (!o.shard.contains(i)) continue;
    ++total;
    if (!done.count(i)) pending.push_back(i);
  }
  SweepProgress progress{done.size(), total, done.size(), 0.0};
  const std::vector<std::string> columns = sweep_columns(spec);
  const std::size_t status_column =
      static_cast<std::size_t>(std::find(columns.begin(), columns.end(), "status") - columns.begin());
  for (const auto& [index, row] : done) progress.failed += row_failed(row, status_column) ? 1 : 0;
  std::vector<std::string> rows(pending.size());
  std::mutex mutex;
  std::exception_ptr failure;
  std::atomic<bool> failed{false};  // the runs not yet started are skipped once the journal fails

  auto body = [&](std::size_t k) {
    if (failed.load(std::memory_order_relaxed)) return;
    rows[k] = sweep_row(spec, pending[k]);
    const std::lock_guard lock(mutex);
    if (failure) return;
    try {
      journal.append(rows[k]);
      ++progress.done;
      progress.failed += row_failed(rows[k], status_column) ? 1 : 0;
      progress.elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (o.progress) o.progress(progress);
    } catch (...) {
      failure = std::current_exception();
      failed = true;
    }
  };
  const int threads = o.threads == 0 ? tbb::task_arena::automatic : static_cast<int>(o.threads);
  // --threads N means N, also above the core count (the default pool has one thread per core).
  std::optional<tbb::global_control> limit;
  if (o.threads > 0) limit.emplace(tbb::global_control::max_allowed_parallelism, o.threads);
  tbb::task_arena arena(threads);
  detail::tsan_ordered_loop(body, [&](const auto& task) {
    arena.execute([&] { tbb::parallel_for(std::size_t{0}, pending.size(), std::size_t{1}, task, tbb::simple_partitioner()); });
  });
  if (failure) std::rethrow_exception(failure);
  journal.sync();

  for (std::size_t k = 0; k < pending.size(); ++k) done.emplace(pending[k], std::move(rows[k]));
  std::string csv = csv_header(spec);
  for (const auto& [index, row] : done) csv += row;
  write_file_atomically(o.out / "sweep.csv", csv);
  write_file_atomically(o.out / "sweep.json", sweep_meta(spec, o.shard, done.size()).dump(2) + "\n");
  progress.elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return progress;
}

}  // namespace visforce
