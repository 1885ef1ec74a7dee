// The exit statuses a script gates on (docs/command-line.md), through the real binary: certify 4
// when the certificate does not hold, margins 4 when the operating point is unstable, sweep 4 when a
// row failed; each with its results written. Each verdict is checked against the written file, not
// against the status alone.
#include <gtest/gtest.h>

#include "cli_fixture.hpp"

namespace {

using namespace visforce::cli_test;
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

// Gain A, short, on a coarse region, no worst-case search: the verdict is the scans', which these
// settings keep (Theorem 2 holds over the whole region of Gain A at γ = 5.54).
std::vector<std::string> certify_gain_a(const std::vector<std::string>& sets) {
  std::vector<std::string> a{"certify", scenario_path("paper_l2_gain_a"), "--out", "cert", "--no-worst-case",
                             "--set", "simulation.duration=1", "--set", "analysis.region.n=[7,9]"};
  for (const std::string& s : sets) {
    a.push_back("--set");
    a.push_back(s);
  }
  return a;
}

TEST_F(CliTest, CertifyExitsZeroWhenTheCertificateHolds) {
  const CliResult r = run(certify_gain_a({}));
  ASSERT_EQ(r.status, 0) << r.err;
  const Json j = Json::parse(read_text(work() / "cert" / "certificate.json"));
  const Json& k = j["loops"]["known"];
  EXPECT_TRUE(k["K_positive_definite"].get<bool>());
  EXPECT_TRUE(k["holds_region"].get<bool>());
  EXPECT_TRUE(k["holds_trajectory"].get<bool>());
  EXPECT_NE(r.out.find("certificate holds"), std::string::npos) << r.out;
}

// γ = 0.5 is below the known loop's γ_min over the region (about 0.9 for Gain A): P(γ) is not
// positive semidefinite there, so the certificate fails, and certificate.json is still written.
TEST_F(CliTest, CertifyExitsFourWhenTheCertificateDoesNotHoldAndWritesIt) {
  const CliResult r = run(certify_gain_a({"analysis.gamma=0.5"}));
  ASSERT_EQ(r.status, 4) << r.err;
  const Json j = Json::parse(read_text(work() / "cert" / "certificate.json"));
  const Json& k = j["loops"]["known"];
  EXPECT_GT(k["gamma_min_region"].get<double>(), 0.5) << "the set γ is below what the region needs";
  EXPECT_FALSE(k["holds_region"].get<bool>());
  EXPECT_NE(r.out.find("certificate does NOT hold"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(work() / "cert" / "gamma_map_known.csv"));
  expect_no_temporary_files(work());
}

std::vector<std::string> margins_at_latency(const std::string& latency) {
  return {"margins", scenario_path("camera_30hz"), "--out", "m", "--set", "analysis.margins.n_rates=3",
          "--set", "analysis.margins.n_latencies=3", "--set", "sensing.camera.latency=" + latency};
}

// camera_30hz at its own latency is stable; 100 ms is beyond its camera delay margin (47.7 ms,
// docs/margins.md), so ρ ≥ 1 there.
TEST_F(CliTest, MarginsExitZeroWhenStableAndFourWhenNot) {
  const CliResult stable = run(margins_at_latency("0"));
  ASSERT_EQ(stable.status, 0) << stable.err;
  EXPECT_LT(Json::parse(read_text(work() / "m" / "margins.json")).value("rho", 2.0), 1.0);

  const CliResult unstable = run(margins_at_latency("0.1"));
  ASSERT_EQ(unstable.status, 4) << unstable.err;
  const Json j = Json::parse(read_text(work() / "m" / "margins.json"));
  EXPECT_GE(j.value("rho", 0.0), 1.0) << "the written file says unstable too";
  EXPECT_TRUE(fs::exists(work() / "m" / "margins_map.csv"));
  EXPECT_NE(unstable.out.find("(unstable)"), std::string::npos) << unstable.out;
}

// Short runs of Gain A; in the failing sweep the first link's mass is drawn around 0.05 kg with sd
// 0.1 (seeded), so some draws are negative: invalid rows.
void write_status_sweep(const fs::path& file, bool with_invalid_rows) {
  write_text(file, "base: " + scenario_path("paper_l2_gain_a") + "\nseed: 3\ngrid:\n  simulation.duration: [0.2]\n" +
                       (with_invalid_rows ? "random:\n  arm.masses[0]: {normal: [0.05, 0.1]}\nruns: 8\n"
                                          : "  controller.target_velocity: [known, unknown]\n"));
}

// The rows of sweep.csv whose status is not ok or assumption_violated.
std::size_t failed_rows(const fs::path& csv, std::size_t& rows) {
  const auto lines = split(read_text(csv), '\n');
  const auto header = split(lines.at(0), ',');
  const auto status = static_cast<std::size_t>(std::find(header.begin(), header.end(), "status") - header.begin());
  std::size_t failed = 0;
  rows = 0;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    if (lines[i].empty()) continue;
    ++rows;
    const std::string s = split(lines[i], ',').at(status);  // no varied value holds a comma here
    failed += s != "ok" && s != "assumption_violated" ? 1 : 0;
  }
  return failed;
}

TEST_F(CliTest, SweepExitsZeroWhenEveryRowRan) {
  write_status_sweep(work() / "s.yaml", false);
  const CliResult r = run({"sweep", "s.yaml", "--out", "sw", "--threads", "1"});
  ASSERT_EQ(r.status, 0) << r.err;
  std::size_t rows = 0;
  EXPECT_EQ(failed_rows(work() / "sw" / "sweep.csv", rows), 0u);
  EXPECT_EQ(rows, 2u);
  EXPECT_EQ(r.err.find("rows failed"), std::string::npos) << r.err;
}

TEST_F(CliTest, SweepExitsFourWhenARowFailedAndStillWritesEveryRow) {
  write_status_sweep(work() / "s.yaml", true);
  const CliResult r = run({"sweep", "s.yaml", "--out", "sw", "--threads", "2"});
  ASSERT_EQ(r.status, 4) << r.err;
  std::size_t rows = 0;
  const std::size_t failed = failed_rows(work() / "sw" / "sweep.csv", rows);
  EXPECT_EQ(rows, 8u) << "every row written";
  ASSERT_GT(failed, 0u) << "seed 3 draws negative masses";
  const std::string message = std::to_string(failed) + " of 8 rows failed";
  EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
  // Resumed from the complete journal, the verdict is the same: it counts the rows, not this start's runs.
  const CliResult again = run({"sweep", "s.yaml", "--out", "sw"});
  EXPECT_EQ(again.status, 4) << again.err;
  EXPECT_NE(again.err.find(message), std::string::npos) << again.err;
}

}  // namespace
