// `visforce margins` through the real binary: margins.json and margins_map.csv of the loop without
// observer and of the estimated loop (the observer's steady state, its margins), against the
// library's own functions on the same scenario.
#include <gtest/gtest.h>

#include "cli_fixture.hpp"
#include "visforce/analysis/margins.hpp"

namespace {

using namespace visforce::cli_test;
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

// A small map: the map's cells are the monodromy's, tested in tests/analysis/.
const std::vector<std::string> kSmallMap{"--set", "analysis.margins.n_rates=3", "--set", "analysis.margins.n_latencies=4"};

std::vector<std::string> margins_args(std::vector<std::string> sets) {
  std::vector<std::string> args{"margins", scenario_path("camera_30hz"), "--out", "res"};
  args.insert(args.end(), kSmallMap.begin(), kSmallMap.end());
  for (const std::string& s : sets) {
    args.push_back("--set");
    args.push_back(s);
  }
  return args;
}

visforce::Scenario scenario(const std::vector<std::string>& sets) {
  std::vector<std::string> all{"analysis.margins.n_rates=3", "analysis.margins.n_latencies=4"};
  all.insert(all.end(), sets.begin(), sets.end());
  return visforce::load_scenario_file(scenario_path("camera_30hz"), all);
}

TEST_F(CliTest, MarginsWithoutObserverHaveNoObserverKey) {
  const CliResult r = run(margins_args({}));
  ASSERT_EQ(r.status, 0) << r.err;
  const Json j = Json::parse(read_text(work() / "res" / "margins.json"));
  EXPECT_FALSE(j.contains("observer"));
  EXPECT_EQ(r.out.find("observer"), std::string::npos) << r.out;
}

// Image predicted with the true depth: stable at every latency scanned, so the camera delay margin
// is none with that reason; the observer's steady state is reported.
TEST_F(CliTest, MarginsOfThePredictedLoopReportTheObserver) {
  const std::vector<std::string> sets{"controller.target_velocity=estimated", "controller.image=predicted"};
  const CliResult r = run(margins_args(sets));
  ASSERT_EQ(r.status, 0) << r.err;
  const Json j = Json::parse(read_text(work() / "res" / "margins.json"));
  ASSERT_TRUE(j.contains("observer")) << j.dump(2);
  const Json& o = j["observer"];
  EXPECT_EQ(o.value("model", ""), "cv");
  EXPECT_EQ(o.value("image", ""), "predicted");
  EXPECT_DOUBLE_EQ(o.value("frame_period", 0.0), 1.0 / 30.0);
  const visforce::Scenario sc = scenario(sets);
  const visforce::SampledLinearisation lin = visforce::linearise_sampled_loop(sc);
  ASSERT_TRUE(lin.observer);
  const visforce::TargetObserver filter(lin.observer->parameters, *lin.observer->parameters.measurement_noise);
  const visforce::SteadyStateObserver ss = visforce::steady_state_observer(filter, 1.0 / 30.0);
  ASSERT_EQ(o["gain"].size(), 2u) << "cv: p and ṗ";
  // The file's numbers are printed exactly (shortest round trip).
  EXPECT_EQ(o["gain"][0].get<double>(), ss.gain[0]);
  EXPECT_EQ(o["gain"][1].get<double>(), ss.gain[1]);
  EXPECT_EQ(o["C_m"].size(), 4u);
  EXPECT_EQ(j["camera"]["delay_margin"], Json()) << j["camera"].dump();
  EXPECT_NE(j["camera"].value("reason", "").find("stable for every camera latency up to 0.5 s"), std::string::npos);
  EXPECT_EQ(j.value("rho", -1.0), visforce::monodromy(lin, *sc.sensing).rho);
  EXPECT_NE(r.out.find("observer (cv, image predicted): steady-state gain"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("camera delay margin: none (stable for every camera latency up to 0.5 s)"), std::string::npos)
      << r.out;
  // 3 rates × 4 latencies and the header, every cell stable.
  const std::string csv = read_text(work() / "res" / "margins_map.csv");
  const auto lines = split(csv, '\n');
  ASSERT_GE(lines.size(), 13u);
  for (std::size_t i = 1; i < lines.size(); ++i) {
    if (lines[i].empty()) continue;
    const auto cells = split(lines[i], ',');
    ASSERT_EQ(cells.size(), 3u) << lines[i];
    EXPECT_LT(std::stod(cells[2]), 1.0) << lines[i];
  }
}

// With observer.depth 30 % too large the frame's measurement depends on q and the loop has a
// camera delay margin again: the file's is the library's.
TEST_F(CliTest, MarginsOfThePredictedLoopWithAWrongDepth) {
  const std::vector<std::string> sets{"controller.target_velocity=estimated", "controller.image=predicted",
                                      "controller.observer.depth=0.65"};
  const CliResult r = run(margins_args(sets));
  ASSERT_EQ(r.status, 0) << r.err;
  const Json j = Json::parse(read_text(work() / "res" / "margins.json"));
  const visforce::Scenario sc = scenario(sets);
  const visforce::Margin m = visforce::camera_delay_margin(visforce::linearise_sampled_loop(sc), *sc.sensing, 0.5);
  ASSERT_TRUE(m.value) << m.reason;
  EXPECT_EQ(j["camera"].value("delay_margin", -1.0), *m.value);
  EXPECT_EQ(j["observer"].value("depth", 0.0), 0.65);
}

}  // namespace
