// The sweep file and its draws: validation naming the key, the order of runs, and the draws'
// reproducibility and laws.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "sweep_fixture.hpp"
#include "visforce/io/scenario_file.hpp"
#include "visforce/sweep/sweep_run.hpp"
#include "visforce/sweep/sweep_spec.hpp"

namespace {

namespace fs = std::filesystem;
using namespace visforce;
using visforce::test::kGainA;
using visforce::test::read_text;
using visforce::test::small_sweep;
using visforce::test::SweepTest;
using visforce::test::write_text;

// The sweep file's own tests, a suite apart from test_sweep.cpp's SweepTest (whose runs are the
// ThreadSanitizer set's, tests/CMakeLists.txt).
class SweepFileTest : public SweepTest {};

SweepSpec load_text(const fs::path& file) { return load_sweep_file(file.string()); }

// The problems load_sweep_file reports for a sweep file, joined; empty when it is valid.
std::string problems(const fs::path& file) {
  try {
    (void)load_sweep_file(file.string());
  } catch (const ScenarioError& e) {
    std::string all;
    for (const auto& p : e.problems()) all += p + "\n";
    return all;
  }
  return "";
}

// --- the draws -------------------------------------------------------------------------------

TEST(SweepRandom, SameSeedAndIndexGiveTheSameDrawsOthersDiffer) {
  SweepRandom a(7, 3), b(7, 3), c(7, 4), d(8, 3);
  const double x = a.uniform01();
  EXPECT_EQ(x, b.uniform01());
  EXPECT_NE(x, c.uniform01());
  EXPECT_NE(x, d.uniform01());
}

TEST(SweepRandom, DistributionsHaveTheirRangeMeanAndSpread) {
  // 20000 draws, each from its own run index as in a sweep: the standard error of a mean is
  // sd / √20000 ≈ 0.007 sd, so 5 standard errors (0.035 sd) bound the sample mean safely while
  // still catching a wrong formula (e.g. a missing factor 2 or a swapped parameter).
  constexpr int n = 20000;
  double su = 0, sn = 0, sn2 = 0, sl = 0;
  for (int i = 0; i < n; ++i) {
    SweepRandom r(42, static_cast<std::uint64_t>(i));
    const double u = r.draw(SweepDistribution::uniform, 2.0, 4.0);
    ASSERT_GE(u, 2.0);
    ASSERT_LT(u, 4.0);
    su += u;
    const double g = r.draw(SweepDistribution::normal, 1.0, 0.1);
    sn += g;
    sn2 += (g - 1.0) * (g - 1.0);
    const double l = r.draw(SweepDistribution::log_uniform, 0.005, 0.05);
    ASSERT_GE(l, 0.005);
    ASSERT_LT(l, 0.05);
    sl += std::log(l);
  }
  EXPECT_NEAR(su / n, 3.0, 0.035 * (2.0 / std::sqrt(12.0)));
  EXPECT_NEAR(sn / n, 1.0, 0.035 * 0.1);
  // The sample variance of a normal has relative standard error √(2/n) ≈ 0.01: 5 of them.
  EXPECT_NEAR(std::sqrt(sn2 / n), 0.1, 0.05 * 0.1);
  // log of a log-uniform draw is uniform on [ln a, ln b].
  const double la = std::log(0.005), lb = std::log(0.05);
  EXPECT_NEAR(sl / n, 0.5 * (la + lb), 0.035 * (lb - la) / std::sqrt(12.0));
}

// --- the sweep file --------------------------------------------------------------------------

TEST_F(SweepFileTest, RunsAreGridPointsTimesDrawsLastGridKeyFastest) {
  const SweepSpec spec = load_text(write_sweep(
      "base: " + kGainA + "\ngrid:\n  controller.K_p: [[80, 40], [5, 2.5]]\n  wall.stiffness: [[200, 0], [400, 0], [300, 0]]\n"
      "random:\n  camera.depth: {uniform: [0.4, 0.6]}\nruns: 2\n"));
  EXPECT_EQ(spec.grid_points(), 6u);
  EXPECT_EQ(spec.run_count(), 12u);
  // Run 5 = grid point 2 (K_p first value, stiffness third), draw 1.
  const auto v = sweep_run_values(spec, 5);
  ASSERT_EQ(v.size(), 3u);
  EXPECT_EQ(v[0], "[80, 40]");
  EXPECT_EQ(v[1], "[300, 0]");
  EXPECT_EQ(v, sweep_run_values(spec, 5));
  EXPECT_NE(v[2], sweep_run_values(spec, 4)[2]);
  const auto cols = sweep_columns(spec);
  ASSERT_GE(cols.size(), 6u);
  EXPECT_EQ(cols[0], "index");
  EXPECT_EQ(cols[1], "controller.K_p");
  EXPECT_EQ(cols[2], "wall.stiffness");
  EXPECT_EQ(cols[3], "camera.depth");
  EXPECT_EQ(cols[4], "status");
  EXPECT_EQ(cols.back(), "message");
  // The base is relative to the sweep file.
  fs::create_directories(root() / "sub");
  fs::copy_file(kGainA, root() / "base.yaml");
  const SweepSpec rel = load_text(write_sweep("base: ../base.yaml\n", "sub/rel.yaml"));
  EXPECT_EQ(rel.run_count(), 1u);
  EXPECT_EQ(fs::canonical(rel.base), fs::canonical(root() / "base.yaml"));
}

TEST_F(SweepFileTest, InvalidSweepFilesNameTheKey) {
  const std::string base = "base: " + kGainA + "\n";
  struct Case {
    std::string text, expect;
  };
  const std::vector<Case> cases = {
      {"seed: 1\n", "base"},
      {"base: nowhere.yaml\n", "nowhere.yaml"},
      {base + "gird:\n  controller.K_p: [[1, 1]]\n", "gird: unknown key"},
      {base + "grid:\n  controller.K_p: [[-5, 2.5]]\n", "controller.K_p[0] = -5"},
      {base + "grid:\n  controller.K_pp: [[5, 2.5]]\n", "controller.K_pp"},
      {base + "grid:\n  arm.masses[5]: [1.0]\n", "arm.masses[5]"},
      {base + "grid:\n  controller.K_p: []\n", "non-empty list"},
      {base + "random:\n  camera.depth: {uniform: [0.6, 0.4]}\n", "random.camera.depth.uniform"},
      {base + "random:\n  camera.depth: {normal: [0.5, -1]}\n", "sd >= 0"},
      {base + "random:\n  camera.depth: {log_uniform: [0, 0.5]}\n", "0 < lo < hi"},
      {base + "random:\n  camera.depth: {gamma: [1, 2]}\n", "unknown distribution"},
      {base + "random:\n  camera.depth: {uniform: [0.4]}\n", "two finite numbers"},
      {base + "random:\n  camera.depth: {uniform: [-0.6, -0.4]}\n", "camera.depth"},
      {base + "random:\n  controller.K_p: {uniform: [1, 2]}\n", "controller.K_p"},
      {base + "grid:\n  camera.depth: [0.5]\nrandom:\n  camera.depth: {uniform: [0.4, 0.6]}\n", "varied twice"},
      // Keys that are not names (a tag without a value, a list): fuzz/regressions/sweep_file/key-not-a-name.
      {base + "random:\n  !controller.K_Fc[1]: {uniform: [0.1, 0.2]}\n", "random: the key"},
      {base + "grid:\n  ? [a, b]\n  : [1]\n", "grid: the key [a, b] is not a name"},
      {base + "? {a: 1}\n: 2\n", "the sweep file: the key {a: 1} is not a name"},
      {base + "random:\n  camera.depth: {[uniform]: [0.4, 0.6]}\n", "random.camera.depth: the key [uniform]"},
      {base + "runs: 0\n", "runs = 0"},
      {base + "runs: 5\n", "runs = 5"},
      {base + "seed: -3\n", "seed = -3"},
      {base + "certify: maybe\n", "certify = maybe"},
      // Each value is valid alone, the combination is not: com 0.25 m on a 0.2 m link.
      {base + "grid:\n  arm.lengths: [[0.3, 0.3], [0.2, 0.3]]\n  arm.com: [[0.25, 0.15]]\n", "grid point"},
  };
  for (const Case& c : cases) {
    const std::string p = problems(write_sweep(c.text));
    EXPECT_NE(p.find(c.expect), std::string::npos) << "file:\n" << c.text << "problems:\n" << p;
  }
  EXPECT_EQ(problems(write_sweep(small_sweep(3))), "");
}

TEST_F(SweepFileTest, ABaseWithItsOwnBaseRunsAsItsExpansion) {
  // scenarios/child.yaml names scenarios/gain_a.yaml (a copy of Gain A) as its base; expanded.yaml
  // is the two written out by hand. The sweeps over either run the same rows.
  const std::string gain_a = read_text(kGainA);
  const auto replaced = [](std::string text, const std::string& find, const std::string& by) {
    const auto at = text.find(find);
    EXPECT_NE(at, std::string::npos) << find;
    return at == std::string::npos ? text : text.replace(at, find.size(), by);
  };
  fs::create_directories(root() / "scenarios");
  write_text(root() / "scenarios/gain_a.yaml", gain_a);
  write_text(root() / "scenarios/child.yaml", "base: gain_a.yaml\nname: child\ncontroller:\n  K_p: [5.0, 2.5]\n");
  const std::string renamed = replaced(gain_a, "name: paper_l2_gain_a", "name: child");
  write_text(root() / "scenarios/expanded.yaml", replaced(renamed, "K_p: [80.0, 40.0]", "K_p: [5.0, 2.5]"));
  // K_xi is Gain A's alone: its element is set in the merged tree, with no fill from the defaults.
  const std::string grid = "grid:\n  simulation.duration: [0.3]\n  controller.K_xi[1]: [4, 6]\n";
  const SweepSpec child = load_text(write_sweep("base: scenarios/child.yaml\n" + grid, "child.yaml"));
  const SweepSpec expanded = load_text(write_sweep("base: scenarios/expanded.yaml\n" + grid, "expanded.yaml"));
  EXPECT_TRUE(child.fills.empty());
  EXPECT_EQ(scenario_to_yaml(load_scenario_text(child.base_text)),
            scenario_to_yaml(load_scenario_file((root() / "scenarios/child.yaml").string())));
  ASSERT_EQ(child.run_count(), 2u);
  for (std::size_t i = 0; i < child.run_count(); ++i) EXPECT_EQ(sweep_row(child, i), sweep_row(expanded, i));

  // The identity covers the whole chain: a change in the base's base is a change of the sweep.
  write_text(root() / "scenarios/gain_a.yaml", replaced(gain_a, "gamma: 5.54", "gamma: 5.55"));
  EXPECT_NE(load_text(root() / "child.yaml").identity, child.identity);

  // A bad base of the base is named under the sweep's base.
  write_text(root() / "scenarios/child.yaml", "base: missing.yaml\nname: child\n");
  const std::string p = problems(root() / "child.yaml");
  const std::string head = "base " + (root() / "scenarios/child.yaml").string() + ": base = missing.yaml (in ";
  EXPECT_NE(p.find(head), std::string::npos) << p;
  EXPECT_NE(p.find("missing.yaml cannot be read"), std::string::npos) << p;
}

TEST_F(SweepFileTest, InvalidSweepExitsTwoAndRunsNothing) {
  const fs::path f = write_sweep("base: " + kGainA + "\ngrid:\n  controller.K_p: [[5, 2.5], [-1, 1]]\n");
  EXPECT_EQ(run({"sweep", f.string(), "--out", (root() / "out").string()}), 2);
  EXPECT_NE(err_.find("controller.K_p"), std::string::npos) << err_;
  EXPECT_FALSE(fs::exists(root() / "out"));
  EXPECT_EQ(run({"sweep", write_sweep(small_sweep(2)).string(), "--shard", "4/3"}), 2);
  EXPECT_NE(err_.find("--shard"), std::string::npos) << err_;
}

}  // namespace
