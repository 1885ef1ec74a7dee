// visforce report: every number in report.md equals the value of the file it names, the loose ends
// are docs/paper-notes.md's, and report.html opens in a browser with every image loaded.
#include <gtest/gtest.h>

#include <cstdio>
#include <regex>

#include <nlohmann/json.hpp>

#include "reproduction_fixture.hpp"
#include "text_files.hpp"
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

TEST(Report, EveryRecordedNumberEqualsItsSource) {
  const auto& r = Reproduction::get();
  const nlohmann::json sources = read_json(r.dir / "report_data" / "report_sources.json");
  ASSERT_GT(sources.size(), 50u);
  for (const auto& s : sources) {
    const std::string file = s.at("file");
    SCOPED_TRACE(file + " " + s.at("pointer").get<std::string>());
    const nlohmann::json doc = read_json(r.dir / file);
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

TEST(Report, EveryNumberInItsTablesIsARecordedOne) {
  const auto& r = Reproduction::get();
  // The verdicts' numbers are outside the tables (tests/report/test_report_verdicts.cpp checks them).
  nlohmann::json sources = nlohmann::json::array();
  for (const auto& s : read_json(r.dir / "report_data" / "report_sources.json")) {
    if (!s.contains("section")) sources.push_back(s);
  }
  std::istringstream md(read_text(r.dir / "report.md"));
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
  EXPECT_GT(table_numbers, 50u);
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

}  // namespace
}  // namespace visforce
