// trajectory.csv and summary.json of a run: the estimated loop's columns xo_hat,yo_hat,vxo_hat,
// vyo_hat after the others (after the sampled ones when present) and summary.json's `observer`;
// the other loops' files without them; a value that is not finite never written as a number.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "visforce/io/output.hpp"
#include "visforce/io/scenario_file.hpp"
#include "visforce/sim/sampled_simulation.hpp"

namespace {

using namespace visforce;

Scenario scenario(const char* name, std::vector<std::string> overrides) {
  overrides.push_back("simulation.duration=0.5");  // long enough for 16 frames and > 64 KiB of rows
  return load_scenario_file(std::string(VISFORCE_SOURCE_DIR "/scenarios/") + name + ".yaml", overrides);
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::vector<std::string> csv_cells(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) out.push_back(cell);
  return out;
}

// The header's columns spelt out, not assembled from the constants under test.
const std::string kPaperColumns = "t,q1,q2,dq1,dq2,x,y,theta,xo,yo,Fx,Fy,fx,fy,cx,cy,s1,s2,xi1,xi2,ud1,ud2,tau1,tau2,V,uv,z";

struct Case {
  const char* label;
  const char* scenario;
  std::vector<std::string> overrides;
  std::string header;
};

class TrajectoryColumns : public ::testing::TestWithParam<Case> {};

// The header, the number of cells per row, and the estimate's cells: the sample's values exactly
// (17 significant digits read back to the same double).
TEST_P(TrajectoryColumns, HeaderAndEstimateCells) {
  const Case& c = GetParam();
  const Scenario sc = scenario(c.scenario, c.overrides);
  const ClosedLoop loop = make_closed_loop(sc);
  const SimulationResult r = simulate(sc, loop);
  ASSERT_EQ(r.status, RunStatus::ok);
  const std::string csv = trajectory_csv(r);
  const auto rows = lines(csv);
  ASSERT_EQ(rows.size(), r.samples.size() + 1);
  EXPECT_EQ(rows[0], c.header);
  const std::size_t n = csv_cells(c.header).size();
  const bool estimated = sc.controller.target_velocity == TargetVelocity::estimated;
  EXPECT_EQ(r.observer.has_value(), estimated);
  for (std::size_t k = 0; k < r.samples.size(); ++k) {
    const auto row = csv_cells(rows[k + 1]);
    ASSERT_EQ(row.size(), n) << "row " << k;
    if (!estimated) continue;
    const LoopSample& s = r.samples[k];
    const double want[] = {s.p_wo_hat[0], s.p_wo_hat[1], s.dp_wo_hat[0], s.dp_wo_hat[1]};
    for (int i = 0; i < 4; ++i) EXPECT_EQ(std::strtod(row[n - 4 + i].c_str(), nullptr), want[i]) << "row " << k;
  }
  if (estimated) {
    // The estimate is the observer's, not a copy of the truth: the two differ once the target
    // moves (it starts at rest in the observer's prior, and moves at 0.05 m/s).
    EXPECT_NE(r.samples.back().dp_wo_hat, r.samples.back().dp_wo);
  }
  // Written through the 64 KiB buffer: the same bytes.
  const std::filesystem::path path = std::filesystem::path(::testing::TempDir()) / (std::string(c.label) + ".csv");
  write_trajectory_csv(path, r);
  std::ifstream in(path, std::ios::binary);
  const std::string written((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(written.size(), 64u * 1024u);
  EXPECT_EQ(written, csv);
}

const std::string kSampledColumns = ",s1_used,s2_used,frame_age";
const std::string kEstimateColumns = ",xo_hat,yo_hat,vxo_hat,vyo_hat";

INSTANTIATE_TEST_SUITE_P(
    Loops, TrajectoryColumns,
    ::testing::Values(
        Case{"continuous_known", "paper_l2_gain_a", {}, kPaperColumns},
        Case{"continuous_unknown", "paper_l2_gain_a", {"controller.target_velocity=unknown"}, kPaperColumns},
        Case{"continuous_estimated", "paper_l2_gain_a", {"controller.target_velocity=estimated"},
             kPaperColumns + kEstimateColumns},
        Case{"sampled_unknown", "camera_30hz", {"controller.target_velocity=unknown"}, kPaperColumns + kSampledColumns},
        Case{"sampled_estimated", "camera_30hz", {"controller.target_velocity=estimated", "controller.image=predicted"},
             kPaperColumns + kSampledColumns + kEstimateColumns}),
    [](const auto& info) { return std::string(info.param.label); });

// summary.json's `observer` holds the result's report; the other loops' summaries have none.
TEST(SummaryObserver, HoldsTheReport) {
  for (const char* name : {"paper_l2_gain_a", "camera_30hz"}) {
    const Scenario sc = scenario(name, {"controller.target_velocity=estimated"});
    const ClosedLoop loop = make_closed_loop(sc);
    const SimulationResult r = simulate(sc, loop);
    ASSERT_TRUE(r.observer.has_value()) << name;
    const nlohmann::ordered_json j = run_summary(sc, loop, r);
    ASSERT_TRUE(j.contains("observer")) << name;
    const auto& o = j.at("observer");
    std::vector<std::string> keys;
    for (const auto& [k, v] : o.items()) keys.push_back(k);
    EXPECT_EQ(keys, (std::vector<std::string>{"velocity_error_energy", "max_position_error", "updates"})) << name;
    EXPECT_EQ(o.at("velocity_error_energy").get<double>(), r.observer->velocity_error_energy) << name;
    EXPECT_EQ(o.at("max_position_error").get<double>(), r.observer->max_position_error) << name;
    EXPECT_EQ(o.at("updates").get<std::uint64_t>(), r.observer->updates) << name;
    EXPECT_GT(r.observer->velocity_error_energy, 0.0) << name;  // the prior's velocity is 0, the target's 0.05 m/s
    // The report's maximum is over the samples the file holds.
    double max_error = 0;
    for (const LoopSample& s : r.samples) max_error = std::max(max_error, (s.p_wo - s.p_wo_hat).norm());
    EXPECT_EQ(r.observer->max_position_error, max_error) << name;
  }
  // The continuous loop's frames are t_j = j / 30 s for t_j <= 0.5 s: j = 0 … 15.
  const Scenario sc = scenario("paper_l2_gain_a", {"controller.target_velocity=estimated"});
  EXPECT_EQ(simulate(sc, make_closed_loop(sc)).observer->updates, 16u);

  for (const char* name : {"paper_l2_gain_a", "camera_30hz"}) {
    const Scenario known = scenario(name, {});
    const ClosedLoop loop = make_closed_loop(known);
    const SimulationResult r = simulate(known, loop);
    EXPECT_FALSE(r.observer.has_value()) << name;
    EXPECT_FALSE(run_summary(known, loop, r).contains("observer")) << name;
  }
}

// ∫‖ṗ_wo − ṗ̂_wo‖² dt against an independent quadrature: the trapezoid rule on the 1 ms samples of
// the file's own columns. The integrand g jumps at each update (t_j = j/30 s, off the sample grid)
// and is smooth between: on an interval where g is monotone the trapezoid is off by at most half
// the width times |Δg|, so the sum of those over the intervals bounds the difference (the smooth
// part's O(Δt²) error is far below it). A missing factor ½ or a missed interval exceeds it.
TEST(SummaryObserver, VelocityErrorEnergyAgreesWithTheSamples) {
  const Scenario sc = scenario("paper_l2_gain_a", {"controller.target_velocity=estimated"});
  const SimulationResult r = simulate(sc, make_closed_loop(sc));
  double trapezoid = 0, bound = 0;
  for (std::size_t k = 1; k < r.samples.size(); ++k) {
    const LoopSample &a = r.samples[k - 1], &b = r.samples[k];
    const double ga = (a.dp_wo - a.dp_wo_hat).squaredNorm(), gb = (b.dp_wo - b.dp_wo_hat).squaredNorm();
    trapezoid += 0.5 * (b.t - a.t) * (ga + gb);
    bound += 0.5 * (b.t - a.t) * std::abs(gb - ga);
  }
  ASSERT_LT(bound, 0.1 * trapezoid);  // else the check below says little
  EXPECT_NEAR(r.observer->velocity_error_energy, trapezoid, bound);
  std::printf("[ measured ] velocity error energy %.6g m^2/s, trapezoid on the samples %.6g (bound %.3g)\n",
              r.observer->velocity_error_energy, trapezoid, bound);
}

// A value that is not finite is null with its reason, never a number and never a bare null.
TEST(SummaryObserver, NonFiniteValuesAreNullWithAReason) {
  ObserverReport report;
  report.velocity_error_energy = std::numeric_limits<double>::infinity();
  report.max_position_error = std::numeric_limits<double>::quiet_NaN();
  report.updates = 3;
  const nlohmann::ordered_json j = observer_summary(report);
  EXPECT_TRUE(j.at("velocity_error_energy").is_null());
  EXPECT_TRUE(j.at("max_position_error").is_null());
  EXPECT_NE(j.at("velocity_error_energy_reason").get<std::string>().find("not finite (inf)"), std::string::npos);
  EXPECT_NE(j.at("max_position_error_reason").get<std::string>().find("not finite (nan)"), std::string::npos);
  EXPECT_EQ(j.at("updates"), 3);
  // Finite values: no reason.
  ObserverReport finite;
  finite.velocity_error_energy = 0.25;
  finite.max_position_error = 0.5;
  finite.updates = 2;
  const nlohmann::ordered_json ok = observer_summary(finite);
  EXPECT_EQ(ok.dump(), R"({"velocity_error_energy":0.25,"max_position_error":0.5,"updates":2})");
}

}  // namespace
