// visforce plot: every figure is a valid image of the size its style sets, the data behind each
// figure is what run and certify wrote, and a script run again in gnuplot/ redraws its figure.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include <nlohmann/json.hpp>

#include "report/gnuplot.hpp"
#include "report/plot_detail.hpp"
#include "reproduction_fixture.hpp"
#include "visforce/io/run_data.hpp"

namespace visforce {
namespace {

using testing::Reproduction;
using testing::read_text;

/// The logical screen size and the number of frames of a GIF, by walking its blocks; frames = 0
/// when the file is not a well-formed GIF.
struct GifInfo {
  unsigned width = 0, height = 0, frames = 0;
};
GifInfo gif_info(const std::string& b) {
  GifInfo g;
  if (b.size() < 13 || (b.compare(0, 6, "GIF89a") != 0 && b.compare(0, 6, "GIF87a") != 0)) return g;
  auto u8 = [&](std::size_t i) { return static_cast<unsigned>(static_cast<unsigned char>(b[i])); };
  auto le16 = [&](std::size_t i) { return u8(i) | (u8(i + 1) << 8); };
  const unsigned width = le16(6), height = le16(8);
  std::size_t i = 13;
  if (u8(10) & 0x80) i += 3u << ((u8(10) & 7) + 1);  // global colour table
  auto skip_sub_blocks = [&] {
    while (i < b.size() && u8(i) != 0) i += u8(i) + 1;
    ++i;
  };
  unsigned frames = 0;
  while (i < b.size()) {
    const unsigned tag = u8(i);
    if (tag == 0x3B) {  // trailer: a complete file
      g = {width, height, frames};
      return g;
    }
    if (tag == 0x21) {  // extension
      i += 2;
      skip_sub_blocks();
    } else if (tag == 0x2C) {  // image descriptor
      if (i + 10 > b.size()) return g;
      const unsigned flags = u8(i + 9);
      i += 10;
      if (flags & 0x80) i += 3u << ((flags & 7) + 1);  // local colour table
      ++i;                                               // LZW minimum code size
      skip_sub_blocks();
      ++frames;
    } else {
      return g;
    }
  }
  return g;
}

/// width and height attributes of the root <svg> element, 0 if missing; the file must be complete.
std::pair<double, double> svg_size(const std::string& s) {
  const auto root = s.find("<svg");
  if (root == std::string::npos || s.find("</svg>") == std::string::npos) return {0, 0};
  auto attr = [&](const std::string& name) {
    const auto a = s.find(" " + name + "=\"", root);
    return a == std::string::npos ? 0.0 : std::atof(s.c_str() + a + name.size() + 3);
  };
  return {attr("width"), attr("height")};
}

struct Expected {
  const char* file;
  unsigned width, height;  // [px], set by the figure's style in src/report/plot*.cpp
};

// Sizes: the default style is 1000 px wide; stacked panels are 380 px high each.
const Expected kFigures[] = {
    {"fig4_xi", 1000, 760}, {"fig5_s", 1000, 760}, {"torques", 1000, 760}, {"fig6_z", 1000, 600},
    {"passivity", 1000, 760}, {"image_plane", 1000, 800}, {"gamma_map", 1400, 600},
};

TEST(Plot, EveryFigureIsAValidPngAndSvgOfItsSize) {
  const auto& r = Reproduction::get();
  for (const Expected& e : kFigures) {
    SCOPED_TRACE(e.file);
    const auto [w, h] = testing::png_size(read_text(r.dir / (std::string(e.file) + ".png")));
    EXPECT_EQ(w, e.width);
    EXPECT_EQ(h, e.height);
    const auto [sw, sh] = svg_size(read_text(r.dir / (std::string(e.file) + ".svg")));
    EXPECT_EQ(sw, e.width);
    EXPECT_EQ(sh, e.height);
    EXPECT_TRUE(std::filesystem::exists(r.dir / "gnuplot" / (std::string(e.file) + ".gp"))) << "the script is kept";
  }
  const auto [w, h] = testing::png_size(read_text(r.dir / "arm_strobe.png"));
  EXPECT_EQ(w, 1400u);  // two runs side by side, 700 px each
  EXPECT_EQ(h, 720u);
}

TEST(Plot, ArmGifIsAnAnimationWithAFrameEveryTwentyFifthOfASecond) {
  const auto& r = Reproduction::get();
  const GifInfo g = gif_info(read_text(r.dir / "arm.gif"));
  EXPECT_EQ(g.width, 760u);  // the size set in src/report/plot_arm.cpp
  EXPECT_EQ(g.height, 900u);
  // 1 s of paper_stability and 2.5 s of Gain A at 25 frames/s, t = 0 included: 26 + 63 frames.
  EXPECT_EQ(g.frames, 26u + 63u);
}

TEST(Plot, TimeSeriesDataAreCopiedFromTrajectoryCsv) {
  const auto& r = Reproduction::get();
  const CsvTable traj = read_csv(r.dir / "paper_stability" / "trajectory.csv");
  const std::string data = read_text(r.dir / "gnuplot" / "fig4_xi__paper_stability.dat");
  std::istringstream is(data);
  std::string line;
  std::getline(is, line);
  EXPECT_EQ(line, "# t xi1 xi2");
  std::size_t k = 0;
  const std::size_t ct = traj.column("t"), c1 = traj.column("xi1"), c2 = traj.column("xi2");
  while (std::getline(is, line)) {
    ASSERT_LT(k, traj.rows());
    EXPECT_EQ(line, traj.text[k][ct] + " " + traj.text[k][c1] + " " + traj.text[k][c2]) << "row " << k;
    ++k;
  }
  EXPECT_EQ(k, traj.rows());
}

TEST(Plot, PassivityDataMatchTheRun) {
  const auto& r = Reproduction::get();
  const CsvTable traj = read_csv(r.dir / "paper_stability" / "trajectory.csv");
  const nlohmann::json summary = read_json(r.dir / "paper_stability" / "summary.json");
  std::istringstream is(read_text(r.dir / "gnuplot" / "passivity__paper_stability.dat"));
  std::string line;
  std::getline(is, line);
  const double V0 = *traj.number(0, traj.column("V"));
  double t = 0, dV = 0, integral = 0, V = 0;
  std::size_t k = 0;
  while (is >> t >> dV >> integral >> V) {
    ASSERT_LT(k, traj.rows());
    EXPECT_EQ(t, *traj.number(k, traj.column("t")));
    EXPECT_EQ(V, *traj.number(k, traj.column("V")));
    EXPECT_EQ(dV, V - V0);  // written with 17 digits: reads back to the same double
    ++k;
  }
  EXPECT_EQ(k, traj.rows());
  // The trapezoidal integral of the sampled uᵀν against the one integrated with the state: the rule's
  // error is h²/12 ∫|d²(uᵀν)/dt²| dt with h = 1 ms; over the paper's fast transient it is about
  // 4e-4 J (of V(0) ≈ 159 J), so 1e-2 J bounds it with margin. A sign, offset or indexing error
  // would be off by joules.
  const double supply = summary.at("supply_integral").get<double>();
  EXPECT_NEAR(integral, supply, 1e-2);
  // V(T) − V(0) is Lemma 1's other side: equal to the supply up to the passivity residual, ~3e-8 J
  // at rtol 1e-9 (README); 1e-6 J leaves room for other integrator settings.
  EXPECT_NEAR(dV, supply, 1e-6);
}

TEST(Plot, GammaMapDataMatchTheCertificate) {
  const auto& r = Reproduction::get();
  const nlohmann::json cert = read_json(r.dir / "paper_l2_gain_a" / "certificate.json");
  for (const std::string loop : {"known", "unknown"}) {
    SCOPED_TRACE(loop);
    const CsvTable map = read_csv(r.dir / "paper_l2_gain_a" / ("gamma_map_" + loop + ".csv"));
    const auto& c = cert.at("loops").at(loop);
    EXPECT_EQ(map.rows(), c.at("region_points_used").get<std::size_t>() + c.at("region_points_excluded").get<std::size_t>());
    double worst = 0;
    std::string plotted = "# q1 q2 gamma_min: the certifiable points of ";
    std::size_t certifiable = 0;
    for (std::size_t k = 0; k < map.rows(); ++k) {
      if (map.text[k][map.column("status")] != "certifiable") continue;
      ++certifiable;
      worst = std::max(worst, *map.number(k, map.column("gamma_min")));
    }
    // The map and certify evaluate γ_min with the same function at the same points: the maximum is the
    // same double.
    ASSERT_TRUE(c.at("gamma_min_region").is_number());
    EXPECT_EQ(worst, c.at("gamma_min_region").get<double>());
    // The plot's data are the certifiable rows, copied.
    std::istringstream is(read_text(r.dir / "gnuplot" / ("gamma_map__paper_l2_gain_a__" + loop + ".dat")));
    std::string line;
    std::getline(is, line);
    std::size_t k = 0, rows = 0;
    while (std::getline(is, line)) {
      while (map.text[k][map.column("status")] != "certifiable") ++k;
      EXPECT_EQ(line, map.text[k][0] + " " + map.text[k][1] + " " + map.text[k][3]);
      ++k;
      ++rows;
    }
    EXPECT_EQ(rows, certifiable);
  }
}

TEST(Plot, NoDataFileHoldsANanOrAnInfinity) {
  const auto& r = Reproduction::get();
  std::size_t files = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(r.dir)) {
    const std::string ext = e.path().extension().string();
    if (ext != ".dat" && ext != ".csv" && ext != ".gp") continue;
    ++files;
    // Every cell or word that strtod would read as NaN or an infinity ("nan", "-inf", "infinity", ...).
    std::string token;
    std::istringstream is(read_text(e.path()));
    while (is >> token) {
      std::istringstream cells(token);
      std::string cell;
      while (std::getline(cells, cell, ',')) {
        char* end = nullptr;
        const double v = std::strtod(cell.c_str(), &end);
        if (end != cell.c_str() && *end == '\0') {
          EXPECT_TRUE(std::isfinite(v)) << e.path() << ": " << cell;
        }
      }
    }
  }
  EXPECT_GT(files, 20u);
}

TEST(Plot, BadInputExitsWith2) {
  const auto& r = Reproduction::get();
  EXPECT_EQ(testing::cli({"plot", "no_such_folder", "--out", "x"}, r.dir), 2);
  EXPECT_EQ(testing::cli({"plot", "paper_stability", "--out", "x", "--figures", "fig7"}, r.dir), 2);
  EXPECT_EQ(testing::cli({"plot", "paper_stability", "--out", "x", "--format", "jpeg"}, r.dir), 2);
  // gamma_map needs a certified folder.
  EXPECT_EQ(testing::cli({"plot", "paper_stability", "--out", "x", "--figures", "gamma_map"}, r.dir), 2);
  // sampling_map needs a sweep folder; a sweep alone has no time series to draw.
  EXPECT_EQ(testing::cli({"plot", "paper_stability", "--out", "x", "--figures", "sampling_map"}, r.dir), 2);
  EXPECT_EQ(testing::cli({"plot", "camera_sweep", "--out", "x", "--figures", "xi"}, r.dir), 2);
}

TEST(Plot, AScriptRunAgainInItsFolderRedrawsItsFigure) {
  // As the README says: `cd gnuplot && gnuplot fig4_xi.gp` writes ../fig4_xi.png. Run on a copy, so
  // that the shared reproduction is not written to while other tests read it.
  const auto& r = Reproduction::get();
  const auto dir = std::filesystem::temp_directory_path() / ("visforce_rerun_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::filesystem::copy(r.dir / "gnuplot", dir / "gnuplot");
  ASSERT_EQ(run_child_process("gnuplot", {"fig4_xi.gp"}, dir / "gnuplot"), 0);
  ASSERT_EQ(run_child_process("gnuplot", {"-e", "fmt='svg'", "fig4_xi.gp"}, dir / "gnuplot"), 0);
  // The same script, data and terminal: the same bytes as visforce plot drew.
  EXPECT_EQ(read_text(dir / "fig4_xi.png"), read_text(r.dir / "fig4_xi.png"));
  EXPECT_EQ(read_text(dir / "fig4_xi.svg"), read_text(r.dir / "fig4_xi.svg"));
  std::filesystem::remove_all(dir);
}

TEST(Gnuplot, AFailingScriptThrowsAndLeavesNoFigure) {
  const auto dir = std::filesystem::temp_directory_path() / ("visforce_gnuplot_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir / kScriptFolder);
  EXPECT_THROW(render_figure(dir, "broken", gnuplot_preamble("broken", {}, "x") + "plot \"no_such_file.dat\"\n",
                             {FigureFormat::png}),
               std::runtime_error);
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    EXPECT_EQ(e.path().filename(), kScriptFolder) << "no figure, not even a temporary one";
  }
  for (const auto& e : std::filesystem::directory_iterator(dir / kScriptFolder)) {
    EXPECT_EQ(e.path().filename(), "broken.gp") << "only the script is left";
  }
  std::filesystem::remove_all(dir);
}

TEST(Gnuplot, TextIsEscapedForEnhancedMode) {
  EXPECT_EQ(gnuplot_text("paper_l2"), "\"paper\\\\_l2\"");
  EXPECT_EQ(gnuplot_text("a\"b"), "\"a\\\"b\"");
  EXPECT_EQ(gnuplot_label("ξ_1"), "\"ξ_1\"");
  EXPECT_EQ(plot_detail::safe_file_name("../a b"), "_.._a_b");
}

}  // namespace
}  // namespace visforce
