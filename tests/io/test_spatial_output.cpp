// What a three-dimensional run writes (io/spatial_output.hpp): trajectory.csv's table read back to
// the samples' values exactly, and summary.json's figures against the samples they summarise.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "visforce/config.hpp"
#if VISFORCE_HAS_URDF
#include "visforce/io/spatial_output.hpp"
#include "visforce/io/spatial_scenario_file.hpp"
#endif

namespace visforce {
namespace {

#if VISFORCE_HAS_URDF

const std::string kPandaWall = VISFORCE_SOURCE_DIR "/scenarios/panda_wall.yaml";

struct PandaRun {
  SpatialScenario sc = load_spatial_scenario_file(kPandaWall, {"simulation.duration=1.5"});
  SpatialClosedLoop loop = make_spatial_loop(sc);
  SpatialSimulationResult r = simulate(sc, loop);
};

const PandaRun& panda() {
  static const PandaRun run;
  return run;
}

TEST(SpatialOutput, TrajectoryCsvReadsBackToTheSamplesExactly) {
  const PandaRun& p = panda();
  ASSERT_EQ(p.r.status, RunStatus::ok);
  const std::vector<std::string> columns = spatial_trajectory_columns(7);
  // t, 7 q, 7 dq, 27 of the task, 7 xi, 7 ud, 7 tau, V, uv, supply_w, z, manipulability.
  ASSERT_EQ(columns.size(), 1u + 14u + 27u + 21u + 5u);
  std::istringstream csv(spatial_trajectory_csv(p.r, 7));
  std::string line;
  std::getline(csv, line);
  std::string header;
  for (std::size_t i = 0; i < columns.size(); ++i) header += (i ? "," : "") + columns[i];
  EXPECT_EQ(line, header);
  std::vector<double> row;
  std::size_t k = 0;
  while (std::getline(csv, line)) {
    ASSERT_LT(k, p.r.samples.size());
    spatial_trajectory_row(p.r.samples[k], row);
    std::istringstream cells(line);
    std::string cell;
    std::size_t i = 0;
    // 17 significant digits read back to the same double.
    while (std::getline(cells, cell, ',')) ASSERT_EQ(std::strtod(cell.c_str(), nullptr), row.at(i++)) << k << " " << columns[i - 1];
    ASSERT_EQ(i, columns.size());
    ++k;
  }
  EXPECT_EQ(k, p.r.samples.size());
  // The named columns hold the sample's named fields.
  const SpatialSample& s = p.r.samples.back();
  spatial_trajectory_row(s, row);
  const auto at = [&](const std::string& name) {
    return row[static_cast<std::size_t>(std::find(columns.begin(), columns.end(), name) - columns.begin())];
  };
  EXPECT_EQ(at("sF"), s.s[0]);
  EXPECT_EQ(at("eRz"), s.s[5]);
  EXPECT_EQ(at("tau7"), s.tau[6]);
  EXPECT_EQ(at("zc"), s.p_cam[2]);
  EXPECT_EQ(at("zt"), s.p_tool[2]);
  EXPECT_EQ(at("z"), s.z_norm);
  // Every column has a name of its own (a table read by name loses none).
  EXPECT_EQ(std::set<std::string>(columns.begin(), columns.end()).size(), columns.size());
  EXPECT_EQ(at("h"), s.height);
}

TEST(SpatialOutput, SummaryFiguresAreThoseOfTheSamples) {
  const PandaRun& p = panda();
  const nlohmann::ordered_json j = spatial_run_summary(p.sc, p.loop, p.r);
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["arm"]["dof"], 7);
  EXPECT_EQ(j["samples"], p.r.samples.size());
  Eigen::VectorXd max_tau = Eigen::VectorXd::Zero(7);
  for (const SpatialSample& s : p.r.samples) max_tau = max_tau.cwiseMax(s.tau.cwiseAbs());
  for (int i = 0; i < 7; ++i) EXPECT_EQ(j["max_abs_tau"][static_cast<std::size_t>(i)].get<double>(), max_tau[i]);
  // Lemma 1 in contact: V(T) − V(0) = ∫uᵀν + ∫xᵀBw to dopri5's tolerance (rtol 1e-9) on the storage's
  // scale; the summary's residual is that difference, and its supplies the samples' integrals.
  const SpatialSample& last = p.r.samples.back();
  EXPECT_EQ(j["supply_integral"].get<double>(), last.uv_integral);
  const double V0 = p.r.samples.front().V;
  EXPECT_LT(std::abs(j["passivity_residual"].get<double>()), 1e-8 * std::max(1.0, V0));
  EXPECT_GT(V0, 0.1) << "the run starts away from x = 0";
  EXPECT_EQ(j["resolved_scenario"], spatial_scenario_to_json(p.sc));
}

TEST(SpatialOutput, TheRunFolderHoldsBothFilesAndNoTemporaryOne) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "visforce_spatial_run";
  std::filesystem::remove_all(dir);
  const PandaRun& p = panda();
  write_spatial_run(p.sc, p.loop, p.r, dir);
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"summary.json", "trajectory.csv"}));
  std::filesystem::remove_all(dir);
}

#endif

}  // namespace
}  // namespace visforce
