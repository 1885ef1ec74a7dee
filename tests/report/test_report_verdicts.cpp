// The report is about the runs it is given: it opens with the verdicts (each claim held or failed,
// with the two numbers it compares), and names a user's scenario for itself, without the paper's labels.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

#include "reproduction_fixture.hpp"
#include "text_files.hpp"
#include "visforce/io/output.hpp"

namespace visforce {
namespace {

namespace fs = std::filesystem;
using testing::Reproduction;
using testing::cli;
using testing::read_text;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream is(text);
  for (std::string line; std::getline(is, line);) lines.push_back(line);
  return lines;
}

/// The verdict line of `claim` (its bold name) on `folder`; "" when there is none.
std::string verdict(const std::string& md, const std::string& claim, const std::string& folder) {
  for (const std::string& line : lines_of(md)) {
    if (line.rfind("- **" + claim + "**", 0) == 0 && line.find("`" + folder + "`") != std::string::npos) return line;
  }
  return "";
}

std::string g3(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

/// A fresh folder under the test's temporary directory.
fs::path fresh(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / (name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void run_cli(const std::vector<std::string>& args, const fs::path& cwd, int status = 0) {
  ASSERT_EQ(cli(args, cwd), status) << args.front();
}

TEST(ReportVerdicts, ThePapersRunsOpenWithOneVerdictLineEachBeforeAnyTable) {
  const auto& r = Reproduction::get();
  const std::string md = read_text(r.dir / "report.md");
  const auto lines = lines_of(md);
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines[0].rfind("# visforce report: ", 0), 0u) << lines[0];
  EXPECT_NE(lines[0].find("paper_stability"), std::string::npos) << "the title names the runs' scenarios";
  std::size_t first_table = lines.size(), first_verdict = lines.size(), verdict_heading = lines.size();
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i] == "## Verdicts" && verdict_heading == lines.size()) verdict_heading = i;
    if (lines[i].rfind("- **", 0) == 0 && first_verdict == lines.size()) first_verdict = i;
    if (lines[i].rfind("|", 0) == 0 && first_table == lines.size()) first_table = i;
  }
  EXPECT_EQ(verdict_heading, 2u) << "the first section";
  EXPECT_LT(first_verdict, first_table);

  // Lemma 1 and Theorem 1 on paper_stability, decided here from summary.json's own fields with the
  // report's documented tolerance (docs/report.md): 10 rtol of the integrated quantities' size.
  const nlohmann::json s = read_json(r.dir / "paper_stability" / "summary.json");
  const double rtol = s.at("resolved_scenario").at("simulation").at("rtol");
  const double V0 = s.at("V_initial"), supply = s.at("supply_integral");
  const double residual = s.at("passivity_residual"), rise = s.at("V_max_increase");
  const std::string lemma = verdict(md, "Lemma 1", "paper_stability");
  ASSERT_FALSE(lemma.empty()) << md.substr(0, 2000);
  const bool lemma_held = std::abs(residual) <= 10 * rtol * std::max(std::abs(V0), std::abs(supply));
  EXPECT_TRUE(lemma_held) << "a run of the paper's own scenario satisfies its lemma";
  EXPECT_NE(lemma.find(lemma_held ? "**held**" : "**failed**"), std::string::npos) << lemma;
  EXPECT_NE(lemma.find("= " + g3(residual) + " J"), std::string::npos) << lemma;
  const std::string theorem1 = verdict(md, "Theorem 1", "paper_stability");
  ASSERT_FALSE(theorem1.empty());
  EXPECT_NE(theorem1.find(rise <= 10 * rtol * std::abs(V0) ? "**held**" : "**failed**"), std::string::npos) << theorem1;
  EXPECT_NE(theorem1.find(g3(rise) + " J"), std::string::npos) << theorem1;

  // Theorem 2 on certify's run: the measured gain against the γ certified along it.
  const nlohmann::json c = read_json(r.dir / "paper_l2_gain_a" / "certificate.json");
  const nlohmann::json& known = c.at("loops").at("known");
  const std::string theorem2 = verdict(md, "Theorem 2", "paper_l2_gain_a");
  ASSERT_FALSE(theorem2.empty());
  EXPECT_NE(theorem2.find("target velocity known"), std::string::npos) << "the known loop's line comes first";
  const bool bound_held = known.at("empirical_l2_gain").get<double>() <= known.at("gamma_min_trajectory").get<double>();
  EXPECT_TRUE(bound_held);
  EXPECT_NE(theorem2.find(bound_held ? "**held**" : "**failed**"), std::string::npos) << theorem2;

  // The sampled loop at its camera, from the margins folder.
  const nlohmann::json m = read_json(r.dir / "margins" / "paper_l2_gain_a" / "margins.json");
  const std::string stable = verdict(md, "The sampled loop is stable at its camera", "margins/paper_l2_gain_a");
  ASSERT_FALSE(stable.empty());
  EXPECT_NE(stable.find(m.at("rho").get<double>() < 1 ? "**held**" : "**failed**"), std::string::npos) << stable;
  const std::string delay = verdict(md, "The camera's latency is within the delay margin", "margins/paper_l2_gain_a");
  ASSERT_FALSE(delay.empty());
  const nlohmann::json& cam = m.at("camera");
  EXPECT_NE(delay.find(cam.at("latency").get<double>() <= cam.at("delay_margin").get<double>() ? "**held**" : "**failed**"),
            std::string::npos)
      << delay;

  // Every verdict number is recorded with its file, apart from the tables' (Report.EveryRecordedNumberEqualsItsSource
  // checks each against its file).
  int recorded = 0;
  for (const auto& e : read_json(r.dir / "report_data" / "report_sources.json")) recorded += e.value("section", "") == "verdicts";
  EXPECT_GE(recorded, 8);
}

TEST(ReportVerdicts, AUsersScenarioIsNamedForItselfWithoutThePapersLabels) {
  const fs::path d = fresh("report_my_wall");
  std::string yaml = read_text(std::string(VISFORCE_SOURCE_DIR) + "/scenarios/paper_stability.yaml");
  const auto at = yaml.find("name: paper_stability");
  ASSERT_NE(at, std::string::npos);
  yaml.replace(at, std::string("name: paper_stability").size(), "name: my_wall");
  write_file_atomically(d / "my_wall.yaml", yaml);
  run_cli({"run", "my_wall.yaml", "--out", "my_wall", "--set", "simulation.duration=1", "--set", "controller.K_p=[2,1]"}, d);
  run_cli({"plot", "--out", ".", "--figures", "xi,s,passivity,arm", "my_wall"}, d);
  run_cli({"report", "."}, d);
  const std::string md = read_text(d / "report.md");
  EXPECT_EQ(lines_of(md).at(0), "# visforce report: my_wall");
  EXPECT_NE(read_text(d / "report.html").find("<title>visforce report: my_wall</title>"), std::string::npos);
  for (const char* label : {"Fig. 4", "Fig. 5", "Fig. 6", "Gain A", "Gain B", "loose end", "the paper states",
                            "paper_stability"}) {
    EXPECT_EQ(md.find(label), std::string::npos) << label;
  }
  EXPECT_NE(md.find("*ξ(t) = q̇ − u_d (20) for `my_wall`.*"), std::string::npos) << "the caption names the scenario";
  EXPECT_NE(md.find("the end-effector's path: poses equally spaced along the path, for `my_wall`."), std::string::npos);
  EXPECT_NE(md.find("| `my_wall` | `my_wall` | analytic model | continuous | known |"), std::string::npos);
  EXPECT_NE(verdict(md, "Lemma 1", "my_wall").find("**held**"), std::string::npos);
  fs::remove_all(d);
}

TEST(ReportVerdicts, AClaimThatFailsShowsFailed) {
  const auto& r = Reproduction::get();
  const fs::path d = fresh("report_failed_claims");
  // A copy of paper_stability whose residual is a hundredth of V(0), far above 10 rtol V(0).
  fs::copy(r.dir / "paper_stability", d / "bad_residual", fs::copy_options::recursive);
  auto s = nlohmann::ordered_json::parse(read_text(d / "bad_residual" / "summary.json"));
  s["passivity_residual"] = 0.01 * s["V_initial"].get<double>();
  write_file_atomically(d / "bad_residual" / "summary.json", s.dump(2) + "\n");
  // Gain B with a 30 Hz camera one frame late: ρ = 1.243 and a margin of 27 ms (docs/margins.md).
  run_cli({"margins", std::string(VISFORCE_SOURCE_DIR) + "/scenarios/paper_l2_gain_b.yaml", "--out", "margins/gain_b_30hz",
           "--set", "sensing.control_rate=1000", "--set", "sensing.camera.rate=30", "--set", "sensing.camera.latency=0.033",
           "--set", "analysis.margins.n_rates=2", "--set", "analysis.margins.n_latencies=2"},
          d, 4);  // 4: the operating point is not stable (docs/command-line.md), the files written
  const nlohmann::json m = read_json(d / "margins" / "gain_b_30hz" / "margins.json");
  ASSERT_GE(m.at("rho").get<double>(), 1.0) << "the precondition: unstable at its camera";
  ASSERT_GT(m.at("camera").at("latency").get<double>(), m.at("camera").at("delay_margin").get<double>());
  run_cli({"report", "."}, d);
  const std::string md = read_text(d / "report.md");
  EXPECT_NE(verdict(md, "Lemma 1", "bad_residual").find("**failed**"), std::string::npos) << md.substr(0, 3000);
  EXPECT_NE(verdict(md, "Theorem 1", "bad_residual").find("**held**"), std::string::npos) << "V itself still decreases";
  EXPECT_NE(verdict(md, "The sampled loop is stable at its camera", "margins/gain_b_30hz").find("**failed**"),
            std::string::npos);
  EXPECT_NE(verdict(md, "The camera's latency is within the delay margin", "margins/gain_b_30hz").find("**failed**"),
            std::string::npos);
  fs::remove_all(d);
}

}  // namespace
}  // namespace visforce
