// The report's section "In three dimensions" (report_spatial.cpp) on folders `visforce run` and
// `visforce certify` write here: it opens a folder of three-dimensional runs alone, every number it
// prints is the file's at its recorded pointer, and a broken torque limit shows failed.
#include <gtest/gtest.h>

#include <filesystem>

#include <nlohmann/json.hpp>

#include "reproduction_fixture.hpp"
#include "text_files.hpp"
#include "visforce/config.hpp"
#include "visforce/report/report.hpp"

namespace visforce {
namespace {

#if VISFORCE_HAS_URDF

namespace fs = std::filesystem;
using test::fresh_test_folder;
using test::read_text;

const std::string kPandaWall = VISFORCE_SOURCE_DIR "/scenarios/panda_wall.yaml";

// Runs the Panda for 1 s into DIR/runs/NAME with `sets`, and certifies it there with 4 starts.
void panda_folder(const fs::path& dir, const std::string& name, const std::vector<std::string>& sets, bool certify) {
  std::vector<std::string> args{"run", kPandaWall, "--out", "runs/" + name, "--set", "simulation.duration=1"};
  args.insert(args.end(), sets.begin(), sets.end());
  testing::cli(args, dir);  // exit 3 when an assumption broke: the folder is written all the same
  if (certify) {
    ASSERT_EQ(testing::cli({"certify", kPandaWall, "--out", "runs/" + name, "--set", "simulation.duration=1", "--set",
                            "analysis.region.starts=4"},
                           dir),
              0);
  }
}

TEST(ReportSpatial, AFolderOfThreeDimensionalRunsOpensWithTheirVerdicts) {
  const fs::path dir = fresh_test_folder("report_spatial");
  panda_folder(dir, "panda_wall", {}, true);
  ReportOptions o;
  o.dir = dir / "runs";
  write_report(o);
  const std::string md = read_text(o.dir / "report.md");
  const auto section = md.find("## In three dimensions");
  ASSERT_NE(section, std::string::npos) << md;
  EXPECT_EQ(md.find("## "), section) << "the first section: there is no planar run";
  EXPECT_EQ(md.find("## Verdicts"), std::string::npos);
  for (const char* claim : {"**Lemma 1** (V(T) − V(0) = ∫uᵀν + ∫xᵀBw), `panda_wall`: **held**",
                            "**Torque limits**, `panda_wall`: **held**", "**Theorem 2** (P(γ) ⪰ 0, known loop), `panda_wall`: **held**"}) {
    EXPECT_NE(md.find(claim), std::string::npos) << claim << "\n" << md;
  }
  // Every number of the section is the file's, printed as recorded.
  const nlohmann::json sources = nlohmann::json::parse(read_text(o.dir / "report_data" / "report_sources.json"));
  std::size_t checked = 0;
  for (const auto& e : sources) {
    if (e.value("section", "") != "three-d" && e["file"].get<std::string>().rfind("panda_wall/", 0) != 0) continue;
    const nlohmann::json file = nlohmann::json::parse(read_text(o.dir / e["file"].get<std::string>()));
    const double v = file.at(nlohmann::json::json_pointer(e["pointer"].get<std::string>())).get<double>();
    char text[64];
    std::snprintf(text, sizeof text, e["format"].get<std::string>().c_str(), v);
    EXPECT_EQ(e["text"].get<std::string>(), std::string(text)) << e.dump();
    EXPECT_NE(md.find(e["text"].get<std::string>()), std::string::npos) << e.dump();
    ++checked;
  }
  EXPECT_GE(checked, 10u);
}

TEST(ReportSpatial, ATorqueAboveItsLimitShowsFailed) {
  const fs::path dir = fresh_test_folder("report_spatial_torque");
  // K_c = 0.03 drives joint 3 beyond its 87 N m on this pose (docs/three-d.md).
  panda_folder(dir, "panda_fast", {"--set", "controller.K_c=[0.03,0.03]", "--set", "simulation.duration=3.5"}, false);
  ReportOptions o;
  o.dir = dir / "runs";
  write_report(o);
  const std::string md = read_text(o.dir / "report.md");
  EXPECT_NE(md.find("**Torque limits**, `panda_fast`: **failed**"), std::string::npos) << md;
  EXPECT_EQ(md.find("**Theorem 2**"), std::string::npos) << "no certificate in the folder, no verdict on it";
}

#endif

}  // namespace
}  // namespace visforce
