// visforce report: every number in report.md equals the value of the file it names, the loose ends
// are docs/paper-notes.md's, and report.html opens in a browser with every image loaded.
#include <gtest/gtest.h>

#include <cstdio>
#include <regex>
#include <set>
#include <tuple>

#include <nlohmann/json.hpp>

#include "reproduction_fixture.hpp"
#include "text_files.hpp"
#include "visforce/config.hpp"
#include "visforce/io/output.hpp"
#include "visforce/io/run_data.hpp"
#include "visforce/report/report.hpp"

namespace visforce {
namespace {

using testing::Reproduction;
using testing::read_text;

/// The numbers of a table cell, in order, leaving out `code spans` (keys, folder and version names).
std::vector<std::string> numbers_in(std::string cell) {
  static const std::regex code("`[^`]*`");
  cell = std::regex_replace(cell, code, " ");
  // A number starts after a character that cannot be part of a name (so the 2 of l2 is not one).
  static const std::regex number("(^|[^A-Za-z0-9_.])(-?[0-9]+(\\.[0-9]+)?(e[-+]?[0-9]+)?)");
  std::vector<std::string> out;
  for (auto it = std::sregex_iterator(cell.begin(), cell.end(), number); it != std::sregex_iterator(); ++it) {
    out.push_back((*it)[2].str());
  }
  return out;
}

std::vector<std::string> cells_of(const std::string& row) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream is(row.substr(1));
  while (std::getline(is, cell, '|')) cells.push_back(cell);
  return cells;
}

/// Each number report_sources.json records in `dir` is printf(format) of the value at its file and
/// pointer; there are more than `at_least` of them.
void expect_every_recorded_number_equals_its_source(const std::filesystem::path& dir, std::size_t at_least) {
  const nlohmann::json sources = read_json(dir / "report_data" / "report_sources.json");
  ASSERT_GT(sources.size(), at_least);
  for (const auto& s : sources) {
    const std::string file = s.at("file");
    SCOPED_TRACE(file + " " + s.at("pointer").get<std::string>());
    const nlohmann::json doc = read_json(dir / file);
    const nlohmann::json::json_pointer p(s.at("pointer").get<std::string>());
    ASSERT_TRUE(doc.contains(p));
    char buf[64];
    // A number printed in other units (ms of a margin in s) records its scale.
    std::snprintf(buf, sizeof buf, s.at("format").get<std::string>().c_str(),
                  doc.at(p).get<double>() * s.value("scale", 1.0));
    std::string expected = buf;
    if (expected == "-0") expected = "0";
    EXPECT_EQ(s.at("text").get<std::string>(), expected);
  }
}

/// Every number in the tables of `dir`/report.md is the next one report_sources.json records (outside
/// the verdicts), in order, and every one recorded is in a table; more than `at_least` of them.
void expect_every_table_number_recorded(const std::filesystem::path& dir, std::size_t at_least) {
  // The verdicts' numbers are outside the tables (tests/report/test_report_verdicts.cpp checks them).
  nlohmann::json sources = nlohmann::json::array();
  for (const auto& s : read_json(dir / "report_data" / "report_sources.json")) {
    if (!s.contains("section")) sources.push_back(s);
  }
  std::istringstream md(read_text(dir / "report.md"));
  // What the paper states, quoted as words: these are the paper's, not a file's.
  const std::vector<std::string> statements = {"s → 0", "ξ → 0", "0, eq. (25)"};
  std::size_t next = 0, table_numbers = 0;
  std::string line;
  while (std::getline(md, line)) {
    if (line.rfind("|", 0) != 0 || line.rfind("|---", 0) == 0) continue;
    const auto cells = cells_of(line);
    // The first cell names the row (a quantity or a key), the others hold values.
    for (std::size_t c = 1; c < cells.size(); ++c) {
      std::string cell = cells[c];
      for (const std::string& s : statements) {
        if (const auto at = cell.find(s); at != std::string::npos) cell.erase(at, s.size());
      }
      for (const std::string& n : numbers_in(cell)) {
        ++table_numbers;
        ASSERT_LT(next, sources.size()) << "a number with no source: " << n << " in " << line;
        EXPECT_EQ(n, sources[next].at("text").get<std::string>()) << line;
        ++next;
      }
    }
  }
  EXPECT_EQ(next, sources.size()) << "every recorded number appears in a table, in order";
  EXPECT_GT(table_numbers, at_least);
}

TEST(Report, EveryRecordedNumberEqualsItsSource) {
  expect_every_recorded_number_equals_its_source(Reproduction::get().dir, 50);
}

TEST(Report, EveryNumberInItsTablesIsARecordedOne) {
  expect_every_table_number_recorded(Reproduction::get().dir, 50);
}

TEST(Report, NamesTheVersionOfEachRun) {
  const auto& r = Reproduction::get();
  const std::string md = read_text(r.dir / "report.md");
  for (const char* run : {"paper_stability", "paper_l2_gain_a", "paper_l2_gain_a_unknown"}) {
    const nlohmann::json s = read_json(r.dir / run / "summary.json");
    EXPECT_NE(md.find("| `" + std::string(run) + "` | `" + s.at("scenario").get<std::string>() + "` |"), std::string::npos);
    EXPECT_NE(md.find("`" + s.at("visforce_version").get<std::string>() + "`"), std::string::npos);
  }
}

TEST(Report, QuotesTheLooseEndsOfThePaperNotesVerbatim) {
  const auto& r = Reproduction::get();
  const std::string notes = read_text(std::string(VISFORCE_SOURCE_DIR) + "/docs/paper-notes.md");
  const std::string md = read_text(r.dir / "report.md");
  // The section's body: from the line after its heading to the next "## " heading or the end.
  const auto heading = notes.find("\n## Where the paper and the physics disagree");
  ASSERT_NE(heading, std::string::npos);
  const auto body = notes.find('\n', heading + 1) + 1;
  const auto next = notes.find("\n## ", body);
  std::string section = notes.substr(body, next == std::string::npos ? std::string::npos : next - body);
  while (!section.empty() && (section.back() == '\n' || section.back() == ' ')) section.pop_back();
  ASSERT_GT(section.size(), 1000u);
  EXPECT_NE(md.find(section), std::string::npos) << "every number of the loose ends is the notes' own";
}

TEST(Report, ListsEveryFigureWithACaption) {
  const auto& r = Reproduction::get();
  const std::string md = read_text(r.dir / "report.md");
  for (const char* f : {"fig4_xi.png", "fig5_s.png", "fig6_z.png", "passivity.png", "torques.png", "image_plane.png",
                        "gamma_map.png", "sampling_map.png", "arm_strobe.png", "arm.gif", "tradeoff.png"}) {
    EXPECT_NE(md.find(std::string("](") + f + ")"), std::string::npos) << f;
  }
  EXPECT_NE(md.find("| `run paper_stability` | 0.25 |"), std::string::npos) << "the timings table";
}

/// printf("%.4g"), the report's format for a gain, of a summary's empirical L2 gain.
std::string gain_text(const std::filesystem::path& summary) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4g", read_json(summary).at("empirical_l2_gain").get<double>());
  return buf;
}

TEST(Report, OnARealCameraTabulatesTheSampledRunsBesideTheContinuousOnes) {
  const auto& r = Reproduction::get();
  const std::string md = read_text(r.dir / "report.md");
  const auto section = md.find("## On a real camera");
  ASSERT_NE(section, std::string::npos);
  const auto end = md.find("\n## ", section + 1);
  const std::string s = md.substr(section, end - section);
  auto row = [&](const std::string& name) {
    const auto at = s.find("| " + name + " |");
    if (at == std::string::npos) return std::vector<std::string>{};
    return cells_of(s.substr(at, s.find('\n', at) - at));
  };
  // Rows: the continuous loop, then 30 Hz without latency and one frame (1/30 s = 33.3 ms) late;
  // columns: loop, known gain, status, unknown gain, status, folders.
  const auto cont = row("continuous loop");
  ASSERT_EQ(cont.size(), 6u);
  EXPECT_EQ(cont[1], " " + gain_text(r.dir / "paper_l2_gain_a" / "summary.json") + " ");
  EXPECT_EQ(cont[3], " " + gain_text(r.dir / "paper_l2_gain_a_unknown" / "summary.json") + " ");
  for (const auto& [name, folder] : {std::pair<std::string, std::string>{"camera 30 Hz, no latency", "paper_l2_gain_a_30hz"},
                                     {"camera 30 Hz, latency 33.3 ms (one frame)", "paper_l2_gain_a_30hz_1frame"}}) {
    SCOPED_TRACE(name);
    const auto cells = row(name);
    ASSERT_EQ(cells.size(), 6u);
    for (const auto& [column, suffix] : {std::pair<std::size_t, std::string>{1, ""}, {3, "_unknown"}}) {
      const auto summary = r.dir / "sampled" / (folder + suffix) / "summary.json";
      const std::string status = read_json(summary).at("status");
      EXPECT_EQ(cells[column + 1], " " + status + " ");
      EXPECT_EQ(cells[column], " " + (status == "failed" ? std::string("— (diverged)") : gain_text(summary)) + " ");
    }
  }
  EXPECT_NE(s.find("](sampling_map.png)"), std::string::npos) << "the map is in the section";
}

/// A report folder made here by hand: one run folder (the report needs one) and two margins folders,
/// Gain A's with every margin, Gain B's with none (each with its reason), and a stand-in for the
/// figure stability_map.png (the report links it, it does not read it).
std::filesystem::path margins_report_folder() {
  namespace fs = std::filesystem;
  const fs::path dir = test::fresh_test_folder("visforce_report_margins");
  fs::create_directories(dir / "run");
  test::write_text(dir / "run" / "summary.json",
                   R"({"scenario": "camera_30hz", "status": "ok", "visforce_version": "test",
                       "resolved_scenario": {"controller": {"target_velocity": "known"}}})");
  test::write_text(dir / "run" / "trajectory.csv", "t,z\n0,1\n");
  const nlohmann::json a = {
      {"scenario", "camera_30hz"}, {"rho", 0.9876}, {"period", 0.1}, {"decay_rate", 0.12479},
      {"control_rate", 1000},
      {"camera", {{"rate", 30}, {"latency", 0.033}, {"delay_margin", 0.0453}, {"delay_margin_frames", 1.359}}},
      {"force_sensor", {{"latency", 0}, {"delay_margin", 0.0021}}},
      {"control_rate_margin", 250}};
  const nlohmann::json b = {
      {"scenario", "paper_l2_gain_b"}, {"rho", 1.25}, {"period", 0.1}, {"decay_rate", -2.2314},
      {"control_rate", 1000},
      {"camera", {{"rate", 30}, {"latency", 0.033}, {"delay_margin", nullptr}, {"delay_margin_frames", nullptr},
                  {"reason", "unstable at latency 0"}}},
      {"force_sensor", {{"latency", 0}, {"delay_margin", nullptr}, {"reason", "unstable at latency 0"}}},
      {"control_rate_margin", nullptr}, {"control_rate_reason", "unstable at every rate of [250, 500, 1000] Hz"}};
  for (const auto& [name, j] : {std::pair<std::string, nlohmann::json>{"paper_l2_gain_a", a}, {"paper_l2_gain_b", b}}) {
    fs::create_directories(dir / "margins" / name);
    test::write_text(dir / "margins" / name / "margins.json", j.dump(2));
    test::write_text(dir / "margins" / name / "margins_map.csv", "camera_rate,latency,rho\n30,0,0.5\n");
  }
  test::write_text(dir / "stability_map.png", "stand-in");
  ReportOptions o;
  o.dir = dir;
  write_report(o);
  return dir;
}

/// The value cell (the second) of the row `name` of the table under `heading` in `md`; "(no row)"
/// when there is none.
std::string row_under(const std::string& md, const std::string& heading, const std::string& name) {
  const auto h = md.find(heading);
  if (h == std::string::npos) return "(no heading)";
  const auto at = md.find("| " + name + " |", h);
  if (at == std::string::npos) return "(no row)";
  const auto cells = cells_of(md.substr(at, md.find('\n', at) - at));
  return cells.size() > 1 ? cells[1] : "(no value)";
}

TEST(Report, OnARealCameraTabulatesEachMarginsFolderWithTheStabilityMap) {
  const auto dir = margins_report_folder();
  const std::string md = read_text(dir / "report.md");
  const auto section = md.find("## On a real camera");
  ASSERT_NE(section, std::string::npos);
  EXPECT_NE(md.find("](stability_map.png)", section), std::string::npos) << md;
  // Gain A: every value is margins.json's, the margins in ms (and frames) to 3 digits.
  const std::string a = "#### `paper_l2_gain_a`";
  EXPECT_EQ(row_under(md, a, "scenario") , " `camera_30hz` ");
  EXPECT_EQ(row_under(md, a, "camera rate [Hz]") , " 30 ");
  EXPECT_EQ(row_under(md, a, "camera latency [ms]") , " 33 ");
  EXPECT_EQ(row_under(md, a, "ρ, the spectral radius of Φ over one period (< 1: locally stable)"), " 0.9876 ") << md;
  EXPECT_EQ(row_under(md, a, "decay rate −ln ρ / P [1/s]") , " 0.1248 ");
  EXPECT_EQ(row_under(md, a, "camera delay margin") , " 45.3 ms (1.36 frames) ");
  EXPECT_EQ(row_under(md, a, "force sensor delay margin") , " 2.1 ms ");
  EXPECT_EQ(row_under(md, a, "control-rate margin (lowest stable control rate) [Hz]") , " 250 ");
  // Gain B: the null margins print their reasons.
  const std::string b = "#### `paper_l2_gain_b`";
  EXPECT_EQ(row_under(md, b, "camera delay margin") , " none: `unstable at latency 0` ");
  EXPECT_EQ(row_under(md, b, "force sensor delay margin") , " none: `unstable at latency 0` ");
  EXPECT_EQ(row_under(md, b, "control-rate margin (lowest stable control rate) [Hz]"),
            " none: `unstable at every rate of [250, 500, 1000] Hz` ");
  EXPECT_EQ(row_under(md, b, "decay rate −ln ρ / P [1/s]") , " -2.231 ");
  std::filesystem::remove_all(dir);
}

TEST(Report, EveryMarginsNumberIsRecordedWithItsSourceAndScale) {
  const auto dir = margins_report_folder();
  const nlohmann::json sources = read_json(dir / "report_data" / "report_sources.json");
  std::size_t margins = 0, verdicts = 0;
  for (const auto& s : sources) {
    const std::string file = s.at("file");
    if (file.rfind("margins/", 0) != 0) continue;
    ++(s.contains("section") ? verdicts : margins);
    SCOPED_TRACE(file + " " + s.at("pointer").get<std::string>());
    const nlohmann::json doc = read_json(dir / file);
    char buf[64];
    std::snprintf(buf, sizeof buf, s.at("format").get<std::string>().c_str(),
                  doc.at(nlohmann::json::json_pointer(s.at("pointer").get<std::string>())).get<double>() *
                      s.value("scale", 1.0));
    EXPECT_EQ(s.at("text").get<std::string>(), buf);
  }
  // Gain A: controller and camera rates, latency, ρ, decay rate, two for the camera's margin, the
  // force sensor's and the control rate's: 9; Gain B: the five before the margins.
  EXPECT_EQ(margins, 14u);
  // The verdicts (ρ against 1, the latency against the margin): Gain A ρ, latency, margin; Gain B,
  // without a margin, ρ and latency.
  EXPECT_EQ(verdicts, 5u);
  std::filesystem::remove_all(dir);
}

/// chromium, or "" when it is not installed.
std::string chromium() {
  for (const char* p : {"/usr/bin/chromium", "/usr/bin/chromium-browser"}) {
    if (std::filesystem::exists(p)) return p;
  }
  return "";
}

std::vector<std::string> chromium_flags(const std::filesystem::path& profile) {
  // Without the background-networking flags Chromium tries to reach its services, which fails
  // on a machine without network.
  return {"--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
          "--disable-background-networking", "--disable-component-update", "--disable-sync",
          "--disable-dev-shm-usage", "--user-data-dir=" + profile.string(), "--virtual-time-budget=10000"};
}

TEST(Report, HtmlOpensInChromiumWithEveryImageLoaded) {
  const std::string browser = chromium();
  if (browser.empty()) GTEST_SKIP() << "chromium is not installed (scripts/install-deps.sh installs it)";
  const auto& r = Reproduction::get();
  const std::string html = read_text(r.dir / "report.html");
  std::size_t images = 0;
  for (auto at = html.find("<img "); at != std::string::npos; at = html.find("<img ", at + 1)) ++images;
  ASSERT_EQ(images, 12u);  // nine figures of the runs, the sweep's sampling map, the stability map, the trade-off
  // A copy of the page with a script that, once everything has loaded, writes what it found into
  // the document: the number of images that decoded and the names of those that did not.
  std::string page = html;
  const std::string script =
      "<script>window.addEventListener('load', () => { const imgs = [...document.images];"
      " const bad = imgs.filter(i => !(i.complete && i.naturalWidth > 0)).map(i => i.src);"
      " document.body.setAttribute('data-images', 'loaded ' + (imgs.length - bad.length) + ' broken [' + bad.join(' ') + ']');"
      " });</script>";
  page.insert(page.rfind("</body>"), script);
  { std::ofstream(r.dir / "report_check.html") << page; }

  const auto profile = r.dir / "chromium-profile";
  std::filesystem::create_directories(profile);
  auto flags = chromium_flags(profile);
  const auto dom_file = r.dir / "dom.html";
  // --dump-dom writes to stdout: run it through a file by a tiny wrapper with no shell of our own.
  flags.push_back("--dump-dom");
  flags.push_back("file://" + (r.dir / "report_check.html").string());
  std::vector<std::string> sh = {"-c", "exec \"$0\" \"$@\" > dom.html 2> chromium.log", browser};
  sh.insert(sh.end(), flags.begin(), flags.end());
  ASSERT_EQ(run_child_process("/bin/sh", sh, r.dir), 0) << read_text(r.dir / "chromium.log");
  const std::string dom = read_text(dom_file);
  EXPECT_NE(dom.find("data-images=\"loaded 12 broken []\""), std::string::npos)
      << dom.substr(0, std::min<std::size_t>(dom.size(), 400));

  // A screenshot of the page as a reader sees it: a PNG of the window's size.
  auto shot = chromium_flags(profile);
  shot.push_back("--window-size=1280,4000");
  shot.push_back("--screenshot=" + (r.dir / "report_screenshot.png").string());
  shot.push_back("file://" + (r.dir / "report.html").string());
  std::vector<std::string> sh_shot = {"-c", "exec \"$0\" \"$@\" 2> chromium-screenshot.log", browser};
  sh_shot.insert(sh_shot.end(), shot.begin(), shot.end());
  ASSERT_EQ(run_child_process("/bin/sh", sh_shot, r.dir), 0) << read_text(r.dir / "chromium-screenshot.log");
  const auto [w, h] = testing::png_size(read_text(r.dir / "report_screenshot.png"));
  EXPECT_EQ(w, 1280u);
  EXPECT_EQ(h, 4000u);
}

// Found by fuzz/fuzz_run_folder.cpp (fuzz/regressions/run_folder/status_a_number): a summary.json
// value of another type than visforce writes is bad input (std::invalid_argument, exit 2) naming
// the folder, not a JSON library's internal error.
TEST(Report, RefusesASummaryOfAnotherShape) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "report_of_another_shape";
  std::filesystem::create_directories(dir / "run");
  write_file_atomically(dir / "run" / "summary.json", R"({"resolved_scenario": {"controller": {}}, "status": 5})");
  write_file_atomically(dir / "run" / "trajectory.csv", "t\n0\n");
  try {
    write_report(ReportOptions{dir, {}, {}});
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(dir.string() + ": a JSON file of its folders is not as visforce wrote it"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "report.md"));
}

/// A report of URDF arms' runs beside a two-link one, made by the `visforce` binary once per test
/// process: paper_stability (the two-link arm), three_link_planar, three_link_l2_gain with its
/// certificate (a small sample, no worst-case search) and its estimated loop; every figure `plot`
/// draws of them, then the report. Short runs: the report does not depend on the duration.
struct UrdfReport {
  std::filesystem::path dir;

  static const UrdfReport& get() {
    static const UrdfReport r = make();
    // Removed when the test process ends (its tests share it).
    static const struct Remove {
      std::filesystem::path dir;
      ~Remove() {
        std::error_code ec;
        std::filesystem::remove_all(dir, ec);
      }
    } remove{r.dir};
    return r;
  }

 private:
  static UrdfReport make() {
    UrdfReport r;
    r.dir = test::fresh_test_folder("visforce_report_urdf");
    const std::string sc = std::string(VISFORCE_SOURCE_DIR) + "/scenarios/";
    auto run = [&](const std::vector<std::string>& a) {
      if (const int s = testing::cli(a, r.dir); s != 0) throw std::runtime_error("visforce exited with " + std::to_string(s));
    };
    run({"run", sc + "paper_stability.yaml", "--out", "paper_stability", "--set", "simulation.duration=0.5"});
    run({"run", sc + "three_link_planar.yaml", "--out", "three_link_planar", "--set", "simulation.duration=0.5"});
    run({"run", sc + "three_link_l2_gain.yaml", "--out", "three_link_l2_gain", "--set", "simulation.duration=1"});
    run({"certify", sc + "three_link_l2_gain.yaml", "--out", "three_link_l2_gain", "--no-worst-case", "--set",
         "simulation.duration=1", "--set", "analysis.region.samples=128"});
    run({"run", sc + "three_link_l2_gain.yaml", "--out", "three_link_l2_gain_estimated", "--set",
         "simulation.duration=1", "--set", "controller.target_velocity=estimated"});
    run({"plot", "--out", ".", "paper_stability", "three_link_planar", "three_link_l2_gain",
         "three_link_l2_gain_estimated"});
    run({"report", "."});
    return r;
  }
};

/// The cells of the row of report.md that starts with `start` ("| quantity | `folder` |"); none when
/// there is no such row.
std::vector<std::string> row_starting(const std::string& md, const std::string& start) {
  const auto at = md.find("\n" + start);
  if (at == std::string::npos) return {};
  return cells_of(md.substr(at + 1, md.find('\n', at + 1) - at - 1));
}

/// "(a, b, ...)" of the list `j` with printf(`format`) per number: the report's cell of a list.
std::string list_text(const nlohmann::json& j, const char* format) {
  std::string out = "(";
  for (std::size_t i = 0; i < j.size(); ++i) {
    char buf[64];
    std::snprintf(buf, sizeof buf, format, j[i].get<double>());
    out += (i ? ", " : "") + std::string(buf);
  }
  return out + ")";
}

#define SKIP_WITHOUT_URDF() \
  if (!VISFORCE_HAS_URDF) GTEST_SKIP() << "a URDF arm needs the robot layer (VISFORCE_WITH_URDF)"

TEST(ReportUrdfArm, EveryNumberEqualsItsSourceAndIsInATable) {
  SKIP_WITHOUT_URDF();
  const auto& r = UrdfReport::get();
  // Four runs' parameters alone hold well over 100 numbers.
  expect_every_recorded_number_equals_its_source(r.dir, 100);
  expect_every_table_number_recorded(r.dir, 100);
}

TEST(ReportUrdfArm, TablesHoldEachJointOfTheSummary) {
  SKIP_WITHOUT_URDF();
  const auto& r = UrdfReport::get();
  const std::string md = read_text(r.dir / "report.md");
  // The paper's table for its scenario on the two-link arm, a table of their own for the URDF arm's.
  EXPECT_NE(md.find("\n## The paper states, visforce measures\n"), std::string::npos);
  const auto urdf_table = md.find("\n### Runs on a URDF arm: the theorems state, the runs measure\n");
  ASSERT_NE(urdf_table, std::string::npos) << md;
  EXPECT_NE(md.find("The runs on the URDF arm `three_link_planar.urdf`, 3 joints are held against the theorems"),
            std::string::npos);
  for (const char* folder : {"three_link_planar", "three_link_l2_gain", "three_link_l2_gain_estimated"}) {
    SCOPED_TRACE(folder);
    const nlohmann::json s = read_json(r.dir / folder / "summary.json");
    ASSERT_EQ(s["final"]["q"].size(), 3u);
    const std::string f = std::string(" | `") + folder + "` |";
    // Columns: quantity, folder, stated, measured, from. q to 4 digits, ξ to 2 (the report's formats).
    const auto q = row_starting(md, "| final q [rad], one per joint" + f);
    ASSERT_EQ(q.size(), 5u);
    EXPECT_EQ(q[3], " " + list_text(s["final"]["q"], "%.4g") + " ");
    const auto xi = row_starting(md, "| final ξ [rad/s], one per joint" + f);
    ASSERT_EQ(xi.size(), 5u);
    EXPECT_EQ(xi[3], " " + list_text(s["final"]["xi"], "%.2g") + " ");
    EXPECT_EQ(xi[2], " ξ → 0 ");
    const auto m = row_starting(md, "| least manipulability √det(J_y J_yᵀ) along the run [m]" + f);
    ASSERT_EQ(m.size(), 5u);
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.4g", s.at("min_manipulability").get<double>());
    EXPECT_EQ(m[3], " " + std::string(buf) + " ");
    EXPECT_GT(md.find("| final q [rad], one per joint" + f), urdf_table) << "in the URDF arm's table";
    // The runs' table names the arm.
    EXPECT_NE(md.find("| `" + std::string(folder) + "` | `" + s.at("scenario").get<std::string>() +
                      "` | the URDF arm `three_link_planar.urdf`, 3 joints | analytic model |"),
              std::string::npos);
  }
  // The two-link run keeps its pair of ξ and no per-joint rows.
  const auto xi = row_starting(md, "| final ξ [rad/s] | `paper_stability` |");
  ASSERT_EQ(xi.size(), 5u);
  EXPECT_EQ(xi[3], " " + list_text(read_json(r.dir / "paper_stability" / "summary.json")["final"]["xi"], "%.2g") + " ");
  EXPECT_EQ(md.find("| final q [rad], one per joint | `paper_stability` |"), std::string::npos);
  EXPECT_NE(md.find("| `paper_stability` | `paper_stability` | the two-link arm |"), std::string::npos);
  // The certificate's γ over the run and over the sample of the region, per loop.
  const nlohmann::json c = read_json(r.dir / "three_link_l2_gain" / "certificate.json");
  for (const char* loop : {"known", "unknown"}) {
    const auto g = row_starting(md, std::string("| certified γ over the region's sample, loop ") + loop +
                                        " | `three_link_l2_gain` |");
    ASSERT_EQ(g.size(), 5u) << loop;
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.4g", c["loops"][loop].at("gamma_min_region").get<double>());
    EXPECT_EQ(g[3], " " + std::string(buf) + " ") << loop;
  }
}

TEST(ReportUrdfArm, EmbedsEveryFigurePlotDrewAndNamesTheArm) {
  SKIP_WITHOUT_URDF();
  const auto& r = UrdfReport::get();
  const std::string md = read_text(r.dir / "report.md");
  // Every picture `visforce plot` drew (its PNGs and the GIF) is in the report, and the report links
  // nothing else.
  std::set<std::string> drawn, shown;
  for (const auto& e : std::filesystem::directory_iterator(r.dir)) {
    const std::string ext = e.path().extension().string();
    if (ext == ".png" || ext == ".gif") drawn.insert(e.path().filename().string());
  }
  static const std::regex image("!\\[[^\\]]*\\]\\(([^)]*)\\)");
  for (auto it = std::sregex_iterator(md.begin(), md.end(), image); it != std::sregex_iterator(); ++it) {
    shown.insert((*it)[1].str());
  }
  EXPECT_EQ(shown, drawn);
  // fig4..6, passivity, torques, image_plane, arm_strobe, arm.gif and the observer's (the estimated run).
  EXPECT_EQ(drawn.size(), 9u);
  EXPECT_TRUE(drawn.count("observer.png"));
  // The per-joint figures say so, naming the arm; no caption is the paper's (not every run is).
  EXPECT_NE(md.find("*ξ(t) = q̇ − u_d (20) for `paper_stability`, `three_link_l2_gain` and `three_link_planar`. "
                    "`three_link_l2_gain` and `three_link_planar` run on the URDF arm `three_link_planar.urdf`, 3 "
                    "joints, a panel per joint"),
            std::string::npos);
  for (const char* paper : {"Fig. 4 of the paper", "Fig. 5 of the paper", "Fig. 6 of the paper"}) {
    EXPECT_EQ(md.find(paper), std::string::npos) << paper;
  }
  // certify writes no gamma map for a URDF arm: the report says why there is none.
  EXPECT_NE(md.find("No map of γ_min(q) is drawn for a URDF arm"), std::string::npos);
}

TEST(ReportUrdfArm, APaperScenarioOnAUrdfArmIsNotThePapers) {
  SKIP_WITHOUT_URDF();
  // paper_stability's name, but the arm of models/two_link.urdf: not one of the paper's experiments.
  const auto dir = test::fresh_test_folder("visforce_report_urdf_paper");
  const std::string arm = std::string("arm={urdf: ") + VISFORCE_SOURCE_DIR +
                          "/models/two_link.urdf, base: base_link, tip: link2, tool: tool, camera: camera_optical}";
  ASSERT_EQ(testing::cli({"run", std::string(VISFORCE_SOURCE_DIR) + "/scenarios/paper_stability.yaml", "--out",
                          "paper_stability", "--set", "simulation.duration=0.2", "--set", arm},
                         dir),
            0);
  ASSERT_EQ(testing::cli({"plot", "--out", ".", "--figures", "xi", "paper_stability"}, dir), 0);
  ReportOptions o;
  o.dir = dir;
  o.paper_notes = std::filesystem::path(VISFORCE_SOURCE_DIR) / "docs" / "paper-notes.md";
  write_report(o);
  const std::string md = read_text(dir / "report.md");
  EXPECT_NE(md.find("\n## The theorems state, the runs measure\n"), std::string::npos) << md;
  EXPECT_EQ(md.find("Where the paper is loose"), std::string::npos);
  EXPECT_EQ(md.find("Fig. 4 of the paper"), std::string::npos);
  EXPECT_EQ(md.find("the paper's (Sec. IV)"), std::string::npos);
  EXPECT_NE(md.find("the URDF arm `two_link.urdf`, 2 joints"), std::string::npos);
  EXPECT_EQ(md.find("| the paper |"), std::string::npos) << "no parameter is the paper's";
  std::filesystem::remove_all(dir);
}

// A URDF arm's summary.json without what the tables read of it is bad input naming the file, the key,
// its value and the rule, and no report is written.
TEST(ReportUrdfArm, RefusesASummaryWithoutEachJoint) {
  const std::filesystem::path dir = test::fresh_test_folder("visforce_report_urdf_bad");
  std::filesystem::create_directories(dir / "run");
  const nlohmann::json good = {
      {"scenario", "three"}, {"status", "ok"},
      {"arm", {{"urdf", "/models/three_link_planar.urdf"}, {"dof", 3}}},
      {"final", {{"q", {0.1, 0.2, 0.3}}, {"s", {0.0, 0.0}}, {"xi", {0.0, 0.0, 0.0}}}},
      {"resolved_scenario", {{"arm", {{"urdf", "/models/three_link_planar.urdf"}}}, {"controller", nlohmann::json::object()}}}};
  test::write_text(dir / "run" / "trajectory.csv", "t\n0\n");
  const std::string file = (dir / "run" / "summary.json").string();
  for (const auto& [pointer, value, message] : std::vector<std::tuple<std::string, nlohmann::json, std::string>>{
           {"/final/q", {0.1, 0.2}, ": final.q is [0.1,0.2]: it must be a list of arm.dof = 3 numbers, one per joint"},
           {"/final/xi", "0", ": final.xi is \"0\": it must be a list of arm.dof = 3 numbers, one per joint"},
           {"/arm/dof", 1, ": arm.dof is 1: it must be the arm's number of joints, an integer of at least 2"},
           {"/arm/dof", 2.5, ": arm.dof is 2.5: it must be the arm's number of joints, an integer of at least 2"},
           {"/arm/urdf", 7, ": arm.urdf is 7: it must name the arm's URDF file"}}) {
    SCOPED_TRACE(pointer + " = " + value.dump());
    nlohmann::json s = good;
    s[nlohmann::json::json_pointer(pointer)] = value;
    test::write_text(dir / "run" / "summary.json", s.dump());
    try {
      write_report(ReportOptions{dir, {}, {}});
      ADD_FAILURE() << "accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(file + message), std::string::npos) << e.what();
    }
    EXPECT_FALSE(std::filesystem::exists(dir / "report.md"));
    EXPECT_FALSE(std::filesystem::exists(dir / "report_data"));
  }
  // The same summary with each joint is a report.
  test::write_text(dir / "run" / "summary.json", good.dump());
  write_report(ReportOptions{dir, {}, {}});
  EXPECT_NE(read_text(dir / "report.md").find("| final q [rad], one per joint | `run` | — | (0.1, 0.2, 0.3) |"),
            std::string::npos);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace visforce
