// Running sweeps through the real binary: rows in run order and identical whatever the thread
// count, each row on the plant it names, a sweep killed with SIGKILL and started again, and shards
// merged into the unsharded sweep.csv byte for byte.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "sweep_fixture.hpp"
#include "visforce/config.hpp"
#include "visforce/io/scenario_file.hpp"
#include "visforce/sweep/sweep.hpp"

namespace {

namespace fs = std::filesystem;
using namespace visforce;
using visforce::test::kCli;
using visforce::test::kGainA;
using visforce::test::lines;
using visforce::test::read_text;
using visforce::test::small_sweep;
using visforce::test::start_sweep;
using visforce::test::write_text;
using visforce::test::SweepTest;

// The fields of one CSV row (RFC 4180 quoting, as sweep.csv writes it).
std::vector<std::string> csv_fields(const std::string& row) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < row.size(); ++i) {
    const char c = row[i];
    if (c == '"') {
      if (quoted && i + 1 < row.size() && row[i + 1] == '"') {
        out.back() += '"';
        ++i;
      } else {
        quoted = !quoted;
      }
    } else if (c == ',' && !quoted) {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  return out;
}

// One row of sweep.csv by column name.
class CsvRow {
 public:
  CsvRow(const std::string& header, const std::string& row) : names_(csv_fields(header)), values_(csv_fields(row)) {}
  std::size_t size() const { return values_.size(); }
  std::string operator[](const std::string& column) const {
    const auto it = std::find(names_.begin(), names_.end(), column);
    if (it == names_.end() || values_.size() != names_.size()) {
      ADD_FAILURE() << "no column " << column;
      return "";
    }
    return values_[static_cast<std::size_t>(it - names_.begin())];
  }

 private:
  std::vector<std::string> names_, values_;
};

// The steps a MuJoCo run of `sc` takes: one per simulation.mujoco_timestep, a step shortened only
// to land on an output sample or a target or disturbance segment's end. When the timestep divides
// the output period and every segment end, that is duration / timestep.
long long mujoco_steps(const Scenario& sc) {
  const double h = sc.mujoco.timestep;
  // 1e-9 of a step: far below one step, far above the rounding of these quotients.
  auto whole = [h](double t) { return std::abs(t / h - std::round(t / h)) < 1e-9; };
  std::vector<double> ends = {sc.simulation.duration, 1.0 / sc.simulation.output_rate};
  sc.plant.target.breakpoints(sc.simulation.duration, ends);
  sc.plant.disturbance.breakpoints(sc.simulation.duration, ends);
  for (const double t : ends) {
    if (!whole(t)) ADD_FAILURE() << t << " s is not a whole number of MuJoCo timesteps (" << h << " s)";
  }
  return std::llround(sc.simulation.duration / h);
}

// --- running ---------------------------------------------------------------------------------

TEST_F(SweepTest, RowsInRunOrderAndIdenticalWhateverTheThreadCount) {
  const fs::path f = write_sweep(small_sweep(6));
  ASSERT_EQ(run({"sweep", f.string(), "--out", "one", "--threads", "1"}), 0) << err_;
  // The run count comes first.
  EXPECT_EQ(out_.rfind("12 runs", 0), 0u) << out_;
  ASSERT_EQ(run({"sweep", f.string(), "--out", "two", "--threads", "2"}), 0) << err_;
  ASSERT_EQ(run({"sweep", f.string(), "--out", "three", "--threads", "3"}), 0) << err_;
  const std::string one = read_text(root() / "one/sweep.csv");
  EXPECT_EQ(one, read_text(root() / "two/sweep.csv"));
  EXPECT_EQ(one, read_text(root() / "three/sweep.csv"));
  const auto rows = lines(one);
  ASSERT_EQ(rows.size(), 13u);
  EXPECT_EQ(rows[0].rfind("index,simulation.duration,controller.K_p,camera.depth,arm.masses[0],controller.K_Fc[1],status,", 0),
            0u)
      << rows[0];
  for (std::size_t i = 1; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].rfind(std::to_string(i - 1) + ",0.3,\"[", 0), 0u) << rows[i];
    EXPECT_NE(rows[i].find(",ok,"), std::string::npos) << rows[i];
  }
  // The same row as the library computes for that run.
  const SweepSpec spec = load_sweep_file(f.string());
  EXPECT_EQ(rows[5] + "\n", sweep_row(spec, 4));
}

TEST_F(SweepTest, FailedRunsKeepTheirRows) {
  // A mass drawn around 0.05 kg with sd 0.1 is often negative: those runs are invalid, but keep
  // their rows, with the rule broken in the message; the sweep exits 4 (rows failed).
  const fs::path f = write_sweep("base: " + kGainA +
                                 "\nseed: 3\ngrid:\n  simulation.duration: [0.1]\nrandom:\n"
                                 "  arm.masses[0]: {normal: [0.05, 0.1]}\nruns: 20\n");
  ASSERT_EQ(run({"sweep", f.string(), "--out", "o", "--threads", "2"}), 4) << err_;
  const auto rows = lines(read_text(root() / "o/sweep.csv"));
  ASSERT_EQ(rows.size(), 21u);
  int invalid = 0, fine = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    if (rows[i].find(",invalid,") != std::string::npos) {
      ++invalid;
      EXPECT_NE(rows[i].find("arm.masses[0]"), std::string::npos) << rows[i];
    } else if (rows[i].find(",ok,") != std::string::npos || rows[i].find(",assumption_violated,") != std::string::npos) {
      ++fine;
    }
  }
  EXPECT_GT(invalid, 0);
  EXPECT_GT(fine, 0);
  EXPECT_EQ(invalid + fine, 20);
}

TEST_F(SweepTest, CertifyAddsTheCertificatesScalars) {
  const fs::path f = write_sweep(small_sweep(1, "certify: true\n"));
  ASSERT_EQ(run({"sweep", f.string(), "--out", "c"}), 0) << err_;
  const auto rows = lines(read_text(root() / "c/sweep.csv"));
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_NE(rows[0].find(",certificate.known.region_gamma_min,"), std::string::npos) << rows[0];
  EXPECT_NE(rows[0].find(",certificate.unknown.run_status,"), std::string::npos) << rows[0];
  // Every row has as many fields as the header (no value here holds a quoted comma after the
  // varied keys, and the grid's K_p is the only quoted field).
  auto fields = [](const std::string& row) {
    std::size_t n = 1;
    bool quoted = false;
    for (char c : row) {
      if (c == '"') quoted = !quoted;
      if (c == ',' && !quoted) ++n;
    }
    return n;
  };
  EXPECT_EQ(fields(rows[1]), fields(rows[0]));
  EXPECT_EQ(fields(rows[2]), fields(rows[0]));
}

TEST_F(SweepTest, AUrdfArmHasAColumnPerJointAndItsCertificate) {
  if (!VISFORCE_HAS_URDF) GTEST_SKIP() << "a URDF arm needs the robot layer (VISFORCE_WITH_URDF)";
  const std::string three = std::string(VISFORCE_SOURCE_DIR) + "/scenarios/three_link_planar.yaml";
  const fs::path f = write_sweep("base: " + three +
                                 "\ngrid:\n  simulation.duration: [0.5]\n  controller.K_p[2]: [0.2, 0.4]\n"
                                 "  simulation.plant: [analytic, mujoco]\ncertify: true\n");
  ASSERT_EQ(run({"sweep", f.string(), "--out", "u", "--threads", "2"}), 0) << err_;
  const auto rows = lines(read_text(root() / "u/sweep.csv"));
  ASSERT_EQ(rows.size(), 5u);
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const CsvRow row(rows[0], rows[i]);
    ASSERT_EQ(row.size(), csv_fields(rows[0]).size()) << rows[i];
    EXPECT_EQ(row["status"], "ok") << rows[i];
    // The row's run is the one `visforce run` makes with the row's keys.
    const std::string out = "run" + std::to_string(i);
    ASSERT_EQ(run({"run", three, "--set", "simulation.duration=0.5", "--set", "controller.K_p[2]=" + row["controller.K_p[2]"],
                   "--set", "simulation.plant=" + row["simulation.plant"], "--out", out}),
              0)
        << err_;
    const nlohmann::json summary = nlohmann::json::parse(read_text(root() / out / "summary.json"));
    for (int j = 0; j < 3; ++j) {
      const std::string k = "[" + std::to_string(j) + "]";
      EXPECT_EQ(std::stod(row["final.q" + k]), summary["final"]["q"][j].get<double>()) << k;
      EXPECT_EQ(std::stod(row["final.xi" + k]), summary["final"]["xi"][j].get<double>()) << k;
    }
    EXPECT_EQ(std::stod(row["min_manipulability"]), summary["min_manipulability"].get<double>());
    if (row["simulation.plant"] == "analytic") {
      // The chain's certificate: K ≻ 0 and the region's sample scanned.
      EXPECT_GT(std::stod(row["certificate.known.K_min_eig"]), 0.0);
      EXPECT_GT(std::stod(row["certificate.known.region_min_manipulability"]), 0.0);
    } else {
      EXPECT_NE(row["message"].find("not certified"), std::string::npos) << rows[i];
    }
  }
  // Another arm in a row: its joint keys no longer fit, and the sweep is refused before it runs.
  const fs::path mixed = write_sweep("base: " + three + "\ngrid:\n  arm.urdf: [" + std::string(VISFORCE_SOURCE_DIR) +
                                     "/models/two_link.urdf]\n");
  EXPECT_EQ(run({"sweep", mixed.string(), "--out", "m"}), 2);
  EXPECT_NE(err_.find("grid.arm.urdf[0] = "), std::string::npos) << err_;
  EXPECT_FALSE(fs::exists(root() / "m" / "sweep.csv"));
}

TEST_F(SweepTest, EachRowRunsOnThePlantItNames) {
  // Gain A cut to 0.5 s, once on each plant.
  const fs::path f = write_sweep("base: " + kGainA +
                                 "\ngrid:\n  simulation.duration: [0.5]\n  simulation.plant: [analytic, mujoco]\n");
  // Without the mujoco layer its row is invalid, which is a failed row: the sweep exits 4, all written.
  ASSERT_EQ(run({"sweep", f.string(), "--out", "p", "--threads", "2"}), VISFORCE_HAS_MUJOCO ? 0 : 4) << err_;
  if (!VISFORCE_HAS_MUJOCO) {
    // Without the mujoco layer the MuJoCo row is refused by name and option; the analytic row runs.
    const auto rows = lines(read_text(root() / "p/sweep.csv"));
    ASSERT_EQ(rows.size(), 3u);
    const CsvRow analytic(rows[0], rows[1]), mujoco(rows[0], rows[2]);
    EXPECT_EQ(analytic["status"], "ok") << rows[1];
    EXPECT_EQ(mujoco["status"], "invalid") << rows[2];
    EXPECT_NE(mujoco["message"].find("simulation.plant = mujoco: needs visforce built with VISFORCE_WITH_MUJOCO=ON"),
              std::string::npos)
        << rows[2];
    return;
  }
  const auto rows = lines(read_text(root() / "p/sweep.csv"));
  ASSERT_EQ(rows.size(), 3u);
  const CsvRow analytic(rows[0], rows[1]), mujoco(rows[0], rows[2]);
  ASSERT_EQ(analytic["simulation.plant"], "analytic");
  ASSERT_EQ(mujoco["simulation.plant"], "mujoco");
  EXPECT_EQ(mujoco["status"], "ok") << rows[2];

  const Scenario sc = load_scenario_file(kGainA, {"simulation.duration=0.5", "simulation.plant=mujoco"});
  const long long expected_steps = mujoco_steps(sc);
  EXPECT_EQ(mujoco["steps"], std::to_string(expected_steps));
  // The analytic plant's adaptive integrator takes another number of steps.
  EXPECT_NE(analytic["steps"], mujoco["steps"]);
  EXPECT_NE(analytic["final.q[0]"], mujoco["final.q[0]"]);

  // The same final values as `visforce run` of that scenario on MuJoCo.
  ASSERT_EQ(run({"run", kGainA, "--out", "direct", "--set", "simulation.duration=0.5", "--set", "simulation.plant=mujoco"}), 0)
      << err_;
  const auto summary = nlohmann::json::parse(read_text(root() / "direct/summary.json"));
  const auto& fin = summary["final"];
  const std::pair<std::string, double> finals[] = {
      {"final.t", fin["t"].get<double>()},       {"final.q[0]", fin["q"][0].get<double>()},
      {"final.q[1]", fin["q"][1].get<double>()}, {"final.s[0]", fin["s"][0].get<double>()},
      {"final.s[1]", fin["s"][1].get<double>()}, {"final.xi[0]", fin["xi"][0].get<double>()},
      {"final.xi[1]", fin["xi"][1].get<double>()}};
  // Both print every double with 17 digits, which reads back exactly: equal, not near.
  for (const auto& [column, value] : finals) EXPECT_EQ(std::stod(mujoco[column]), value) << column;
  EXPECT_EQ(mujoco["steps"], std::to_string(summary["steps"].get<long long>()));
  EXPECT_EQ(std::stod(mujoco["V_final"]), summary["V_final"].get<double>());
}

TEST_F(SweepTest, CertifyOnAMujocoRowNeitherCrashesNorTouchesTheAnalyticRows) {
  if (!VISFORCE_HAS_MUJOCO) GTEST_SKIP() << "built without the mujoco layer";
  const std::string grid = "base: " + kGainA + "\ncertify: true\ngrid:\n  simulation.duration: [0.3]\n  simulation.plant: ";
  const fs::path both = write_sweep(grid + "[analytic, mujoco]\n", "both.yaml");
  const fs::path alone = write_sweep(grid + "[analytic]\n", "alone.yaml");
  ASSERT_EQ(run({"sweep", both.string(), "--out", "both"}), 0) << err_;
  ASSERT_EQ(run({"sweep", alone.string(), "--out", "alone"}), 0) << err_;
  const auto rows = lines(read_text(root() / "both/sweep.csv"));
  ASSERT_EQ(rows.size(), 3u);
  // The analytic row is the one a sweep without the MuJoCo row writes, certificate included.
  const auto alone_rows = lines(read_text(root() / "alone/sweep.csv"));
  ASSERT_EQ(alone_rows.size(), 2u);
  EXPECT_EQ(rows[1], alone_rows[1]);
  const CsvRow analytic(rows[0], rows[1]), mujoco(rows[0], rows[2]);
  EXPECT_EQ(analytic["status"], "ok");
  EXPECT_NE(analytic["certificate.known.region_gamma_min"], "");
  // The MuJoCo row keeps its own run; the analysis layer refuses to certify it (the certificates are
  // of the analytic model), so its certificate fields are empty and the message says why.
  ASSERT_EQ(mujoco.size(), csv_fields(rows[0]).size()) << rows[2];
  EXPECT_EQ(mujoco["status"], "ok") << rows[2];
  EXPECT_EQ(mujoco["steps"],
            std::to_string(mujoco_steps(load_scenario_file(kGainA, {"simulation.duration=0.3", "simulation.plant=mujoco"}))));
  EXPECT_EQ(mujoco["certificate.known.run_status"], "") << rows[2];
  EXPECT_EQ(mujoco["certificate.unknown.run_status"], "") << rows[2];
  EXPECT_NE(mujoco["message"].find("not certified: simulation.plant = mujoco"), std::string::npos) << rows[2];
}

// Rendered cameras on the sweep's worker threads: each run makes, uses and frees its own GL context
// and MuJoCo renderer while another run renders (make test-tsan runs this under ThreadSanitizer).
TEST_F(SweepTest, ARenderedSweepIsTheSameOnOneAndTwoThreads) {
  if (!VISFORCE_HAS_VISION) GTEST_SKIP() << "built without the vision layer";
  // vision_30hz cut to 0.2 s (7 frames) at 160 x 120, 4 runs: most of the time is each run's set-up.
  const fs::path f = write_sweep("base: " + std::string(VISFORCE_SOURCE_DIR) + "/scenarios/vision_30hz.yaml\n" +
                                 "seed: 5\ngrid:\n  simulation.duration: [0.2]\n  simulation.output_rate: [100]\n"
                                 "  camera.image_size: [[160, 120]]\n  controller.K_p: [[80, 40], [60, 30]]\n"
                                 "random:\n  camera.depth: {uniform: [0.45, 0.55]}\nruns: 2\n");
  ASSERT_EQ(run({"sweep", f.string(), "--out", "one", "--threads", "1"}), 0) << err_;
  ASSERT_EQ(run({"sweep", f.string(), "--out", "two", "--threads", "2"}), 0) << err_;
  const std::string one = read_text(root() / "one/sweep.csv");
  EXPECT_EQ(read_text(root() / "two/sweep.csv"), one);
  const auto rows = lines(one);
  ASSERT_EQ(rows.size(), 5u);
  for (std::size_t i = 1; i < rows.size(); ++i) EXPECT_EQ(CsvRow(rows[0], rows[i])["status"], "ok") << rows[i];
}

TEST_F(SweepTest, KilledAndRestartedSweepEqualsAnUninterruptedOne) {
  const fs::path f = write_sweep(small_sweep(150));
  ASSERT_EQ(run({"sweep", f.string(), "--out", "whole", "--threads", "2"}), 0) << err_;
  const std::string whole = read_text(root() / "whole/sweep.csv");
  ASSERT_EQ(lines(whole).size(), 301u);

  const fs::path out = root() / "killed";
  const fs::path journal = out / "sweep.journal";
  const pid_t pid = start_sweep(f, out, root() / "killed.log");
  ASSERT_GE(pid, 0);
  // Kill it once a few rows are in the journal (polling; the sweep takes far longer than that).
  std::size_t seen = 0;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (std::chrono::steady_clock::now() < give_up) {
    seen = fs::exists(journal) ? lines(read_text(journal)).size() : 0;
    if (seen >= 6) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the sweep finished before it could be killed";
  const std::size_t journal_rows = lines(read_text(journal)).size() - 1;
  EXPECT_GE(journal_rows, 5u);
  EXPECT_LT(journal_rows, 300u);
  EXPECT_FALSE(fs::exists(out / "sweep.csv"));

  ASSERT_EQ(run({"sweep", f.string(), "--out", out.string(), "--threads", "2"}), 0) << err_;
  EXPECT_NE(out_.find("resumed"), std::string::npos) << out_;
  EXPECT_EQ(read_text(out / "sweep.csv"), whole);
  // Started again once more, it runs nothing and writes the same.
  ASSERT_EQ(run({"sweep", f.string(), "--out", out.string()}), 0) << err_;
  EXPECT_NE(out_.find("300 resumed"), std::string::npos) << out_;
  EXPECT_EQ(read_text(out / "sweep.csv"), whole);
}

// A second `visforce sweep` on a folder in use is refused at once, naming the holder's process id;
// once the first has ended (killed here), the folder is free again and the sweep resumes.
TEST_F(SweepTest, ASecondSweepOnAFolderInUseIsRefusedAtOnce) {
  // 1,000 runs on one thread: seconds, so that the first is still running when the second starts.
  const fs::path f = write_sweep(small_sweep(500));
  const fs::path out = root() / "busy";
  const pid_t pid = start_sweep(f, out, root() / "busy.log");
  ASSERT_GE(pid, 0);
  // Wait until the first holds the lock (its process id is in the file) and has rows in its journal.
  const std::string holder = std::to_string(pid) + "\n";
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (std::chrono::steady_clock::now() < give_up) {
    if (fs::exists(out / "sweep.lock") && read_text(out / "sweep.lock") == holder && fs::exists(out / "sweep.journal") &&
        lines(read_text(out / "sweep.journal")).size() >= 3) {
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  const int second = run({"sweep", f.string(), "--out", out.string()});
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the first sweep finished before the second started";
  EXPECT_EQ(second, 2) << err_;
  EXPECT_NE(err_.find("is in use by another visforce sweep (process " + std::to_string(pid) + ","), std::string::npos)
      << err_;
  EXPECT_FALSE(fs::exists(out / "sweep.csv"));
  ASSERT_EQ(run({"sweep", f.string(), "--out", out.string(), "--threads", "2"}), 0) << err_;
  EXPECT_NE(out_.find("resumed"), std::string::npos) << out_;
}

// A journal edited by something else is refused with exit 2; the file's line is named.
TEST_F(SweepTest, AJournalWithAForeignLineIsRefused) {
  const fs::path f = write_sweep(small_sweep(2));
  ASSERT_EQ(run({"sweep", f.string(), "--out", "edited"}), 0) << err_;
  const fs::path journal = root() / "edited" / "sweep.journal";
  const auto rows = lines(read_text(journal));
  ASSERT_EQ(rows.size(), 5u);  // the header and 4 runs
  write_text(journal, rows[0] + "\n" + rows[1] + "\n" + rows[1] + "\n");
  EXPECT_EQ(run({"sweep", f.string(), "--out", "edited"}), 2);
  EXPECT_NE(err_.find("sweep.journal:3: run"), std::string::npos) << err_;
  EXPECT_NE(err_.find("again (first on line 2)"), std::string::npos) << err_;
}

TEST_F(SweepTest, AnotherSweepsJournalIsRefused) {
  ASSERT_EQ(run({"sweep", write_sweep(small_sweep(2)).string(), "--out", "o"}), 0) << err_;
  EXPECT_EQ(run({"sweep", write_sweep(small_sweep(3), "other.yaml").string(), "--out", "o"}), 2);
  EXPECT_NE(err_.find("another sweep"), std::string::npos) << err_;
}

TEST_F(SweepTest, ThreeShardsMergeIntoTheUnshardedSweep) {
  const fs::path f = write_sweep(small_sweep(7));
  ASSERT_EQ(run({"sweep", f.string(), "--out", "whole"}), 0) << err_;
  std::size_t rows = 0;
  for (int i = 1; i <= 3; ++i) {
    ASSERT_EQ(run({"sweep", f.string(), "--out", "part" + std::to_string(i), "--shard", std::to_string(i) + "/3"}), 0)
        << err_;
    rows += lines(read_text(root() / ("part" + std::to_string(i)) / "sweep.csv")).size() - 1;
  }
  EXPECT_EQ(rows, 14u);  // disjoint and complete
  ASSERT_EQ(run({"sweep-merge", "part3", "part1", "part2", "--out", "merged"}), 0) << err_;
  EXPECT_EQ(read_text(root() / "merged/sweep.csv"), read_text(root() / "whole/sweep.csv"));
  // A missing shard, or one given twice, is bad input.
  EXPECT_EQ(run({"sweep-merge", "part1", "part2", "--out", "bad"}), 2);
  EXPECT_NE(err_.find("shard 3/3 is missing"), std::string::npos) << err_;
  EXPECT_EQ(run({"sweep-merge", "part1", "part1", "part2", "part3", "--out", "bad"}), 2);
}

}  // namespace
