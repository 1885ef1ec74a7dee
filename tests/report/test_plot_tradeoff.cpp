// tradeoff from a tune folder written here by hand: the points with a margin (in ms), the frontier,
// the given and tuned gains from tune.json, the bound analysis.gamma; and `visforce plot` telling a
// tune folder from the others.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "reproduction_fixture.hpp"
#include "text_files.hpp"
#include "visforce/report/plot.hpp"

namespace visforce {
namespace {

namespace fs = std::filesystem;
using test::fresh_test_folder;
using test::read_text;
using test::write_text;

// Three points with a margin (two on the frontier) and one without (unstable at zero latency).
const char* kTradeoff =
    "K_xi1,K_xi2,K_p1,K_p2,K_Fc1,K_Fc2,gamma,rho,delay_margin,frontier\n"
    "5,5,80,40,0.5,0.015,0.9,0.77,0.047,1\n"
    "2,3,60,15,0.5,0.015,2.5,0.4,0.04,0\n"
    "2,2.5,100,10,0.5,0.015,5.5,0.66,0.29,1\n"
    "100,100,4,24,0.5,0.015,5.6,2,,0\n";

const char* kTuneJson = R"({"scenario": "camera_30hz", "gamma_bound": 5.54,
  "before": {"gamma_region": 0.9, "camera_delay_margin": 0.047},
  "after": {"gamma_region": 5.5, "camera_delay_margin": 0.29}})";

struct TradeoffFolder {
  fs::path dir = fresh_test_folder("visforce_tradeoff");
  TradeoffFolder() {
    fs::create_directories(dir / "tuned");
    write_text(dir / "tuned" / "tune.json", kTuneJson);
    write_text(dir / "tuned" / "tradeoff.csv", kTradeoff);
  }
  ~TradeoffFolder() { fs::remove_all(dir); }
  PlotOptions options() const {
    PlotOptions o;
    o.out_dir = dir / "figs";
    o.formats = {FigureFormat::png};
    o.figures = {"tradeoff"};
    return o;
  }
};

std::vector<std::vector<double>> tradeoff_rows(const std::string& text) {
  std::vector<std::vector<double>> rows;
  std::istringstream is(text);
  for (std::string line; std::getline(is, line);) {
    if (!line.empty() && line[0] == '#') continue;
    std::istringstream ls(line);
    std::vector<double> row;
    for (double v; ls >> v;) row.push_back(v);
    rows.push_back(row);
  }
  return rows;
}

// Margins are written ×1000 (s to ms): 1e-12 covers that rounding of numbers of order 100.
void expect_tradeoff_rows(const std::vector<std::vector<double>>& got, const std::vector<std::vector<double>>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) {
    ASSERT_EQ(got[i].size(), want[i].size()) << "row " << i;
    for (std::size_t k = 0; k < want[i].size(); ++k) EXPECT_NEAR(got[i][k], want[i][k], 1e-12) << "row " << i;
  }
}

TEST(Tradeoff, ThePointsTheFrontierAndTheGivenAndTunedGains) {
  TradeoffFolder f;
  plot_runs({}, f.options(), {}, {}, {load_tune(f.dir / "tuned")});
  const fs::path g = f.dir / "figs" / "gnuplot";
  expect_tradeoff_rows(tradeoff_rows(read_text(g / "tradeoff__tuned.dat")), {{47, 0.9}, {40, 2.5}, {290, 5.5}});
  expect_tradeoff_rows(tradeoff_rows(read_text(g / "tradeoff__tuned__frontier.dat")), {{47, 0.9}, {290, 5.5}});
  expect_tradeoff_rows(tradeoff_rows(read_text(g / "tradeoff__tuned__given_tuned.dat")), {{47, 0.9}, {290, 5.5}});
  const std::string script = read_text(g / "tradeoff.gp");
  EXPECT_NE(script.find("1 without a margin left out"), std::string::npos) << script;
  EXPECT_NE(script.find("analysis.gamma = 5.54"), std::string::npos) << script;
  EXPECT_TRUE(fs::exists(f.dir / "figs" / "tradeoff.png"));
}

TEST(Tradeoff, RefusesWithoutATuneFolderAndTellsOneFromOthers) {
  TradeoffFolder f;
  EXPECT_THROW(plot_runs({}, f.options(), {}, {}, {}), std::invalid_argument);
  write_text(f.dir / "tuned" / "tradeoff.csv", "K_xi1,gamma\n1,2\n");
  try {
    plot_runs({}, f.options(), {}, {}, {load_tune(f.dir / "tuned")});
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no column delay_margin"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(is_tune_folder(f.dir / "tuned"));
  fs::remove(f.dir / "tuned" / "tune.json");
  EXPECT_THROW(load_tune(f.dir / "tuned"), std::invalid_argument);
}

TEST(Tradeoff, PlotCommandDrawsItFromATuneFolder) {
  TradeoffFolder f;
  ASSERT_EQ(testing::cli({"plot", "tuned", "--out", "figs", "--format", "png"}, f.dir), 0);
  EXPECT_TRUE(fs::exists(f.dir / "figs" / "tradeoff.png"));
  EXPECT_FALSE(fs::exists(f.dir / "figs" / "fig4_xi.png"));
}

}  // namespace
}  // namespace visforce
