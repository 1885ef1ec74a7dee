// End-to-end tests of the visforce command line (issue section 5), through the real binary.
// Each test works in a fresh temporary folder: the binary runs with work/ as its current
// directory, its stdout and stderr go to files beside work/, so "writes nothing" means that
// work/ holds exactly what the test put there.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "visforce/io/output.hpp"
#include "text_files.hpp"
#include "visforce/io/scenario_file.hpp"

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

const std::string kCli = VISFORCE_CLI;
const fs::path kScenarios = fs::path(VISFORCE_SOURCE_DIR) / "scenarios";

std::string scenario_path(const std::string& name) { return (kScenarios / (name + ".yaml")).string(); }

std::vector<std::string> shipped_scenarios() {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(kScenarios)) {
    if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

using visforce::test::quote;
using visforce::test::read_text;
using visforce::test::write_text;

struct CliResult {
  int status = -1;  // the exit status, or -1 when the process did not exit normally
  std::string out, err;
};

// A fresh folder per test: root/work is the binary's current directory.
class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = visforce::test::fresh_test_folder("visforce_cli");
    fs::create_directories(work());
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(root_, ec);
  }

  fs::path root() const { return root_; }
  fs::path work() const { return root_ / "work"; }

  CliResult run(const std::vector<std::string>& args) const {
    std::string cmd = std::string("cd ") + quote(work().string()) + " && " + quote(kCli);
    for (const auto& a : args) {
      cmd += ' ';
      cmd += quote(a);
    }
    cmd += " >";
    cmd += quote((root_ / "stdout.txt").string());
    cmd += " 2>";
    cmd += quote((root_ / "stderr.txt").string());
    const int rc = std::system(cmd.c_str());
    CliResult r;
    r.status = (rc != -1 && WIFEXITED(rc)) ? WEXITSTATUS(rc) : -1;
    r.out = read_text(root_ / "stdout.txt");
    r.err = read_text(root_ / "stderr.txt");
    return r;
  }

  // Every path under work/, relative to it.
  std::set<std::string> listing() const {
    std::set<std::string> names;
    for (const auto& e : fs::recursive_directory_iterator(work())) {
      names.insert(fs::relative(e.path(), work()).string());
    }
    return names;
  }

 private:
  fs::path root_;
};

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::string part;
  std::stringstream ss(s);
  while (std::getline(ss, part, sep)) parts.push_back(part);
  if (!s.empty() && s.back() == sep) parts.emplace_back();
  return parts;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

void expect_no_temporary_files(const fs::path& dir) {
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << "left over: " << e.path();
  }
}

// trajectory.csv: the exact header, `rows` samples on the grid t = k / rate, 27 finite numbers
// in every row, and no nan/inf text anywhere.
void expect_valid_trajectory(const std::string& csv, std::size_t rows, double rate) {
  EXPECT_EQ(lower(csv).find("nan"), std::string::npos);
  EXPECT_EQ(lower(csv).find("inf"), std::string::npos);
  ASSERT_FALSE(csv.empty());
  ASSERT_EQ(csv.back(), '\n');
  const auto lines = split(csv.substr(0, csv.size() - 1), '\n');
  ASSERT_GE(lines.size(), 1u);
  EXPECT_EQ(lines[0], "t,q1,q2,dq1,dq2,x,y,theta,xo,yo,Fx,Fy,fx,fy,cx,cy,s1,s2,xi1,xi2,ud1,ud2,tau1,tau2,V,uv,z");
  ASSERT_EQ(lines.size(), rows + 1) << "header plus one row per sample";
  int bad_rows = 0;
  for (std::size_t k = 1; k < lines.size() && bad_rows < 5; ++k) {
    const auto cells = split(lines[k], ',');
    bool ok = cells.size() == 27;
    EXPECT_EQ(cells.size(), 27u) << "row " << k;
    for (const auto& c : cells) {
      char* end = nullptr;
      const double v = std::strtod(c.c_str(), &end);
      const bool number = !c.empty() && end == c.c_str() + c.size() && std::isfinite(v);
      EXPECT_TRUE(number) << "row " << k << ": \"" << c << "\"";
      ok = ok && number;
    }
    // 17 significant digits read back to the very double that was written, and the simulator
    // computes the grid as k / output_rate, so the comparison is exact.
    const double t = std::strtod(cells.empty() ? "" : cells[0].c_str(), nullptr);
    EXPECT_EQ(t, static_cast<double>(k - 1) / rate) << "row " << k;
    ok = ok && t == static_cast<double>(k - 1) / rate;
    if (!ok) ++bad_rows;  // stop after a few bad rows: one failure per row would drown the log
  }
}

// No NaN may hide in summary.json either: nlohmann writes a NaN as null, so a null is allowed only
// for empirical_l2_gain, and only when w_energy = 0.
void expect_finite_json(const Json& j, const std::string& where, const Json& summary) {
  if (j.is_object()) {
    for (const auto& [k, v] : j.items()) expect_finite_json(v, where + "/" + k, summary);
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) expect_finite_json(j[i], where + "/" + std::to_string(i), summary);
  } else if (j.is_null()) {
    EXPECT_EQ(where, "/empirical_l2_gain") << "null (perhaps a NaN) at " << where;
    EXPECT_EQ(summary.value("w_energy", -1.0), 0.0) << "empirical_l2_gain is null but w_energy is not 0";
  } else if (j.is_number_float()) {
    EXPECT_TRUE(std::isfinite(j.get<double>())) << where;
  }
}

void expect_number_pair(const Json& j, const std::string& what) {
  ASSERT_TRUE(j.is_array()) << what;
  ASSERT_EQ(j.size(), 2u) << what;
  EXPECT_TRUE(j[0].is_number() && j[1].is_number()) << what;
}

// The fields of issue section 5, with their types.
void expect_summary_fields(const Json& s) {
  for (const char* key : {"scenario", "status", "resolved_scenario", "final", "max_abs_dq", "max_abs_tau",
                          "min_abs_det_J", "min_Fx", "V_initial", "V_final", "V_max_increase", "supply_integral",
                          "passivity_residual", "z_energy", "w_energy", "empirical_l2_gain", "steps",
                          "rhs_evaluations", "events"}) {
    EXPECT_TRUE(s.contains(key)) << "summary.json lacks " << key;
    if (!s.contains(key)) return;  // the checks below index every field
  }
  EXPECT_TRUE(s["scenario"].is_string());
  EXPECT_TRUE(s["status"].is_string());
  EXPECT_TRUE(s["resolved_scenario"].is_object());
  const Json& fin = s["final"];
  ASSERT_TRUE(fin.is_object());
  EXPECT_TRUE(fin.contains("t") && fin["t"].is_number());
  for (const char* key : {"q", "s", "xi"}) {
    ASSERT_TRUE(fin.contains(key)) << "final." << key;
    expect_number_pair(fin[key], std::string("final.") + key);
  }
  for (const char* key : {"max_abs_dq", "max_abs_tau", "min_abs_det_J", "min_Fx", "V_initial", "V_final",
                          "V_max_increase", "supply_integral", "passivity_residual", "z_energy", "w_energy"}) {
    EXPECT_TRUE(s[key].is_number()) << key << " = " << s[key].dump();
  }
  EXPECT_TRUE(s["empirical_l2_gain"].is_number() || s["empirical_l2_gain"].is_null());
  EXPECT_TRUE(s["steps"].is_number_unsigned());
  EXPECT_GT(s["steps"].get<double>(), 0);
  EXPECT_TRUE(s["rhs_evaluations"].is_number_unsigned());
  EXPECT_GE(s["rhs_evaluations"].get<double>(), s["steps"].get<double>());  // at least one per step
  ASSERT_TRUE(s["events"].is_array());
  for (const Json& e : s["events"]) {
    EXPECT_TRUE(e.contains("t") && e["t"].is_number()) << e.dump();
    EXPECT_TRUE(e.contains("kind") && e["kind"].is_string()) << e.dump();
    EXPECT_TRUE(e.contains("detail") && e["detail"].is_string()) << e.dump();
  }
  expect_finite_json(s, "", s);
}

Json read_summary(const fs::path& path) {
  const std::string text = read_text(path);
  EXPECT_EQ(lower(text).find("nan"), std::string::npos);
  EXPECT_EQ(lower(text).find("infinity"), std::string::npos);
  Json j = Json::parse(text, nullptr, false);
  EXPECT_FALSE(j.is_discarded()) << "summary.json is not JSON: " << path;
  return j.is_discarded() ? Json::object() : j;
}

bool has_event(const Json& summary, const std::string& kind) {
  if (!summary.contains("events")) return false;
  for (const Json& e : summary["events"]) {
    if (e.value("kind", "") == kind) return true;
  }
  return false;
}

// --- every shipped scenario ------------------------------------------------------------------

class CliScenario : public CliTest, public ::testing::WithParamInterface<std::string> {};

TEST_P(CliScenario, RunsAndWritesCompleteOutput) {
  const std::string name = GetParam();
  const std::string file = scenario_path(name);
  const CliResult r = run({"run", file, "--out", "res"});
  ASSERT_EQ(r.status, 0) << r.err;
  const fs::path dir = work() / "res";
  ASSERT_TRUE(fs::exists(dir / "trajectory.csv"));
  ASSERT_TRUE(fs::exists(dir / "summary.json"));
  expect_no_temporary_files(dir);

  const Json s = read_summary(dir / "summary.json");
  expect_summary_fields(s);
  EXPECT_EQ(s.value("scenario", ""), name);
  EXPECT_EQ(s.value("status", ""), "ok");
  EXPECT_TRUE(s.value("events", Json::array()).empty()) << s["events"].dump();
  // The resolved scenario is the file with its defaults, exactly as the library resolves it.
  const visforce::Scenario sc = visforce::load_scenario_file(file);
  EXPECT_EQ(s["resolved_scenario"], visforce::scenario_to_json(sc));
  EXPECT_DOUBLE_EQ(s["final"].value("t", -1.0), sc.simulation.duration);

  const double rows = sc.simulation.duration * sc.simulation.output_rate + 1;
  ASSERT_EQ(rows, std::floor(rows)) << "the paper scenarios have a whole number of samples";
  expect_valid_trajectory(read_text(dir / "trajectory.csv"), static_cast<std::size_t>(rows),
                          sc.simulation.output_rate);
}

INSTANTIATE_TEST_SUITE_P(Shipped, CliScenario, ::testing::ValuesIn(shipped_scenarios()),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

TEST(CliScenarios, ThePaperScenariosAreShipped) {
  const auto names = shipped_scenarios();
  for (const char* n : {"paper_stability", "paper_l2_gain_a", "paper_l2_gain_b"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  }
}

TEST_F(CliTest, DefaultOutputFolderIsOutName) {
  const CliResult r = run({"run", scenario_path("paper_stability"), "--set", "simulation.duration=0.05"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(work() / "out" / "paper_stability" / "trajectory.csv"));
  EXPECT_TRUE(fs::exists(work() / "out" / "paper_stability" / "summary.json"));
  // 0.05 s at 1000 Hz: 51 samples.
  expect_valid_trajectory(read_text(work() / "out" / "paper_stability" / "trajectory.csv"), 51, 1000.0);
}

TEST_F(CliTest, NonDefaultOutputRateAndShortDurationGiveTheirGrid) {
  const CliResult r = run({"run", scenario_path("paper_l2_gain_a"), "--out", "a/b", "--set", "simulation.duration=0.3",
                           "--set", "simulation.output_rate=40"});
  ASSERT_EQ(r.status, 0) << r.err;
  // 0.3 s at 40 Hz: 13 samples at t = k / 40.
  expect_valid_trajectory(read_text(work() / "a" / "b" / "trajectory.csv"), 13, 40.0);
  const Json s = read_summary(work() / "a" / "b" / "summary.json");
  expect_summary_fields(s);
  EXPECT_EQ(s["resolved_scenario"]["simulation"].value("duration", 0.0), 0.3);
}

// --- determinism -----------------------------------------------------------------------------

TEST_F(CliTest, SameScenarioTwiceIsByteIdentical) {
  struct Config {
    std::string file;
    std::vector<std::string> sets;
  };
  const Config configs[] = {
      {scenario_path("paper_l2_gain_b"), {"--set", "simulation.duration=1"}},
      {scenario_path("paper_stability"),
       {"--set", "simulation.duration=0.5", "--set", "simulation.integrator=rk4", "--set", "disturbance.force=[0.5,-0.3]",
        "--set", "disturbance.interval=[0.1,0.2]"}},
  };
  int i = 0;
  for (const Config& c : configs) {
    const std::string a = std::string("a") + std::to_string(i), b = std::string("b") + std::to_string(i);
    ++i;
    std::vector<std::string> args_a{"run", c.file, "--out", a}, args_b{"run", c.file, "--out", b};
    args_a.insert(args_a.end(), c.sets.begin(), c.sets.end());
    args_b.insert(args_b.end(), c.sets.begin(), c.sets.end());
    ASSERT_EQ(run(args_a).status, 0) << c.file;
    ASSERT_EQ(run(args_b).status, 0) << c.file;
    const std::string csv_a = read_text(work() / a / "trajectory.csv");
    EXPECT_GT(csv_a.size(), 1000u);
    EXPECT_TRUE(csv_a == read_text(work() / b / "trajectory.csv")) << c.file << ": trajectory.csv differs";
    EXPECT_TRUE(read_text(work() / a / "summary.json") == read_text(work() / b / "summary.json"))
        << c.file << ": summary.json differs";
  }
}

// --- bad input: exit 2, a message naming the key on stderr, nothing written ------------------

struct BadInvocation {
  const char* description;
  std::vector<std::string> args;  // "@S/" is replaced by the scenarios folder
  const char* message;            // stderr must contain this
};

void PrintTo(const BadInvocation& b, std::ostream* os) { *os << b.description; }

class CliBadInput : public CliTest, public ::testing::WithParamInterface<BadInvocation> {};

TEST_P(CliBadInput, ExitsTwoNamesTheProblemAndWritesNothing) {
  // Two broken files next to the binary's working directory.
  std::string typo = read_text(scenario_path("paper_stability"));
  const auto pos = typo.find("  masses:");
  ASSERT_NE(pos, std::string::npos);
  typo.replace(pos, 9, "  mass:");
  write_text(work() / "typo.yaml", typo);
  write_text(work() / "malformed.yaml", "name: [unclosed\narm: {\n");
  const auto before = listing();

  std::vector<std::string> args;
  for (std::string a : GetParam().args) {
    if (a.rfind("@S/", 0) == 0) a = (kScenarios / a.substr(3)).string();
    args.push_back(a);
  }
  const CliResult r = run(args);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find(GetParam().message), std::string::npos) << "stderr:\n" << r.err;
  EXPECT_TRUE(r.out.empty()) << "stdout:\n" << r.out;
  EXPECT_FALSE(fs::exists(work() / "res"));
  EXPECT_FALSE(fs::exists(work() / "out"));
  EXPECT_EQ(listing(), before);
}

const BadInvocation kBadInvocations[] = {
    {"unknown_key_in_file", {"run", "typo.yaml", "--out", "res"}, "arm.mass: unknown key"},
    {"unknown_key_via_set", {"run", "@S/paper_stability.yaml", "--out", "res", "--set", "controller.Kp=[1,1]"}, "controller.Kp: unknown key"},
    {"negative_mass_via_set", {"run", "@S/paper_stability.yaml", "--out", "res", "--set", "arm.masses[1]=-1"}, "arm.masses[1] = -1: must be > 0"},
    {"negative_mass_default_out", {"run", "@S/paper_stability.yaml", "--set", "arm.masses[1]=-1"}, "arm.masses[1] = -1"},
    {"set_index_out_of_range", {"run", "@S/paper_stability.yaml", "--out", "res", "--set", "arm.masses[2]=1"}, "arm.masses[2]"},
    {"singular_start_via_set", {"run", "@S/paper_stability.yaml", "--out", "res", "--set", "initial.q=[0.5,0]"}, "initial.q = [0.5, 0]"},
    {"missing_file", {"run", "nofile.yaml", "--out", "res"}, "nofile.yaml"},
    {"malformed_yaml", {"run", "malformed.yaml", "--out", "res"}, "not valid YAML"},
    {"bad_flag", {"run", "@S/paper_stability.yaml", "--out", "res", "--bogus"}, "--bogus"},
    {"missing_scenario_argument", {"run", "--out", "res"}, "scenario"},
    {"no_subcommand", {}, "subcommand"},
    // CLI11 reads an unknown subcommand as a stray positional and reports the missing subcommand.
    {"unknown_subcommand", {"simulate", "@S/paper_stability.yaml"}, "subcommand"},
    {"dump_of_bad_scenario", {"run", "typo.yaml", "--dump-scenario"}, "arm.mass"},
    {"validate_typo", {"validate", "typo.yaml"}, "arm.mass: unknown key"},
    {"validate_zero_duration", {"validate", "@S/paper_l2_gain_a.yaml", "--set", "simulation.duration=0"}, "simulation.duration = 0: must be > 0"},
    {"validate_missing_file", {"validate", "nofile.yaml"}, "nofile.yaml"},
    {"validate_malformed", {"validate", "malformed.yaml"}, "not valid YAML"},
    // The certificates are of the analytic model: on the MuJoCo plant they are refused, never silently analytic.
    {"certify_on_mujoco", {"certify", "@S/paper_l2_gain_a.yaml", "--out", "res", "--set", "simulation.plant=mujoco"},
     "simulation.plant = mujoco: certify simulates the analytic plant"},
};

INSTANTIATE_TEST_SUITE_P(Table, CliBadInput, ::testing::ValuesIn(kBadInvocations),
                         [](const ::testing::TestParamInfo<BadInvocation>& info) { return std::string(info.param.description); });

TEST_F(CliTest, EveryProblemIsPrintedOnItsOwnLine) {
  const CliResult r = run({"validate", scenario_path("paper_stability"), "--set", "arm.masses[0]=0", "--set",
                           "camera.depth=-1", "--set", "simulation.integrator=euler"});
  EXPECT_EQ(r.status, 2);
  for (const char* m : {"arm.masses[0] = 0", "camera.depth = -1", "simulation.integrator = euler"}) {
    EXPECT_NE(r.err.find(m), std::string::npos) << m << "\nstderr:\n" << r.err;
  }
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 3) << r.err;
}

// --- validate --------------------------------------------------------------------------------

TEST_F(CliTest, ValidateAcceptsEveryShippedScenarioAndWritesNothing) {
  for (const auto& name : shipped_scenarios()) {
    const CliResult r = run({"validate", scenario_path(name)});
    EXPECT_EQ(r.status, 0) << name << ": " << r.err;
    EXPECT_NE(r.out.find("valid"), std::string::npos) << r.out;
  }
  EXPECT_TRUE(listing().empty());
}

// --- --dump-scenario -------------------------------------------------------------------------

TEST_F(CliTest, DumpScenarioIsValidAndReproducesTheRun) {
  const std::vector<std::string> sets{"--set", "simulation.duration=0.4", "--set", "controller.K_p=[5,2.5]"};
  std::vector<std::string> dump_args{"run", scenario_path("paper_l2_gain_a"), "--out", "res", "--dump-scenario"};
  dump_args.insert(dump_args.end(), sets.begin(), sets.end());
  const CliResult d = run(dump_args);
  ASSERT_EQ(d.status, 0) << d.err;
  EXPECT_TRUE(listing().empty()) << "--dump-scenario must not run nor write";
  const std::string dump = d.out;
  ASSERT_FALSE(dump.empty());

  // The dump is the resolved scenario, defaults included, with the overrides applied.
  std::vector<std::string> overrides{"simulation.duration=0.4", "controller.K_p=[5,2.5]"};
  const visforce::Scenario expected = visforce::load_scenario_file(scenario_path("paper_l2_gain_a"), overrides);
  EXPECT_EQ(visforce::scenario_to_yaml(expected), dump);
  EXPECT_NE(dump.find("com: [0.15, 0.15]"), std::string::npos) << dump;
  EXPECT_NE(dump.find("K_p: [5, 2.5]"), std::string::npos) << dump;

  const fs::path dumped = root() / "dumped.yaml";  // outside work/
  write_text(dumped, dump);
  const CliResult v = run({"validate", dumped.string()});
  EXPECT_EQ(v.status, 0) << v.err;
  // Dumping the dump changes nothing.
  const CliResult dd = run({"run", dumped.string(), "--dump-scenario"});
  EXPECT_EQ(dd.status, 0) << dd.err;
  EXPECT_EQ(dd.out, dump);

  std::vector<std::string> original{"run", scenario_path("paper_l2_gain_a"), "--out", "from_file"};
  original.insert(original.end(), sets.begin(), sets.end());
  ASSERT_EQ(run(original).status, 0);
  ASSERT_EQ(run({"run", dumped.string(), "--out", "from_dump"}).status, 0);
  const std::string csv = read_text(work() / "from_file" / "trajectory.csv");
  EXPECT_GT(csv.size(), 1000u);
  EXPECT_TRUE(csv == read_text(work() / "from_dump" / "trajectory.csv")) << "trajectory.csv differs";
  EXPECT_TRUE(read_text(work() / "from_file" / "summary.json") == read_text(work() / "from_dump" / "summary.json"))
      << "summary.json differs";
}

// --- runs that break an assumption: exit 3, files written, event listed ----------------------

TEST_F(CliTest, UnilateralWallWithPullingForceLosesContact) {
  // F_dx = -5 N asks the arm to pull on the wall, which a unilateral wall cannot do.
  const CliResult r = run({"run", scenario_path("paper_stability"), "--out", "res/nested", "--set",
                           "wall.contact=unilateral", "--set", "controller.desired_force=-5", "--set",
                           "simulation.duration=0.5"});
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_NE(r.err.find("contact_lost"), std::string::npos) << r.err;
  const fs::path dir = work() / "res" / "nested";
  ASSERT_TRUE(fs::exists(dir / "summary.json"));
  ASSERT_TRUE(fs::exists(dir / "trajectory.csv"));
  expect_no_temporary_files(dir);
  const Json s = read_summary(dir / "summary.json");
  expect_summary_fields(s);
  EXPECT_EQ(s.value("status", ""), "assumption_violated");
  EXPECT_TRUE(has_event(s, "contact_lost")) << s["events"].dump();
  for (const Json& e : s["events"]) {
    EXPECT_GE(e.value("t", -1.0), 0.0);
    EXPECT_LE(e.value("t", 1e9), 0.5);
  }
  // The run still finishes: every sample of 0.5 s at 1000 Hz is written.
  expect_valid_trajectory(read_text(dir / "trajectory.csv"), 501, 1000.0);
}

TEST_F(CliTest, UnilateralWallWithPushingForceKeepsContact) {
  // The contrast to the test above: a unilateral wall alone, with the paper's F_dx = 18 N.
  const CliResult r = run({"run", scenario_path("paper_stability"), "--out", "res", "--set", "wall.contact=unilateral",
                           "--set", "simulation.duration=0.5"});
  EXPECT_EQ(r.status, 0) << r.err;
  const Json s = read_summary(work() / "res" / "summary.json");
  EXPECT_EQ(s.value("status", ""), "ok");
  EXPECT_FALSE(has_event(s, "contact_lost")) << s["events"].dump();
}

TEST_F(CliTest, TargetOutsideASmallImage) {
  // c_ey(0) = -310 px (Sec. IV-A) lies outside a 64 x 48 image, whose edge is at |f_y| = 24 px.
  const CliResult r = run({"run", scenario_path("paper_stability"), "--out", "res", "--set", "camera.image_size=[64,48]",
                           "--set", "simulation.duration=0.2"});
  EXPECT_EQ(r.status, 3) << r.err;
  const fs::path dir = work() / "res";
  ASSERT_TRUE(fs::exists(dir / "summary.json"));
  expect_no_temporary_files(dir);
  const Json s = read_summary(dir / "summary.json");
  expect_summary_fields(s);
  EXPECT_EQ(s.value("status", ""), "assumption_violated");
  ASSERT_TRUE(has_event(s, "target_outside_image")) << s["events"].dump();
  EXPECT_EQ(s["events"][0].value("kind", ""), "target_outside_image");
  EXPECT_EQ(s["events"][0].value("t", -1.0), 0.0);  // already outside at the start
  expect_valid_trajectory(read_text(dir / "trajectory.csv"), 201, 1000.0);
}

TEST_F(CliTest, TargetInsideALargeImage) {
  // The contrast: the transient's image stays well inside ±2000 px (it peaks near 520 px).
  const CliResult r = run({"run", scenario_path("paper_stability"), "--out", "res", "--set",
                           "camera.image_size=[4000,4000]", "--set", "simulation.duration=1"});
  EXPECT_EQ(r.status, 0) << r.err;
  const Json s = read_summary(work() / "res" / "summary.json");
  EXPECT_FALSE(has_event(s, "target_outside_image")) << s["events"].dump();
}

}  // namespace
