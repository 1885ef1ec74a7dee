#pragma once
// What the command-line tests share: the fixture that runs the real binary in a fresh folder, and
// checks of the files a run writes.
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

namespace visforce::cli_test {


namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

inline const std::string kCli = VISFORCE_CLI;
inline const fs::path kScenarios = fs::path(VISFORCE_SOURCE_DIR) / "scenarios";

inline std::string scenario_path(const std::string& name) { return (kScenarios / (name + ".yaml")).string(); }

// The shipped scenarios of the two-link arm (urdf: false) or of planar URDF arms (urdf: true, those
// whose arm names a URDF file: chain layer, docs/planar-chain.md), or (spatial: true) the
// three-dimensional ones (docs/three-d.md), by name.
inline std::vector<std::string> shipped_scenarios(bool urdf = false, bool spatial = false) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(kScenarios)) {
    if (e.path().extension() != ".yaml") continue;
    std::ifstream in(e.path());
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    // A three-dimensional scenario (task: {space: spatial}) is on a URDF arm too, but a kind of its own.
    const bool is_spatial = text.find("\ntask:") != std::string::npos;
    if (is_spatial != spatial) continue;
    if (spatial || (text.find("\n  urdf:") != std::string::npos) == urdf) names.push_back(e.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

using visforce::test::quote;
using visforce::test::read_text;
using visforce::test::write_text;

using CliResult = visforce::test::CommandResult;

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
    return visforce::test::run_command(work(), root_, kCli, args);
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

inline std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::string part;
  std::stringstream ss(s);
  while (std::getline(ss, part, sep)) parts.push_back(part);
  if (!s.empty() && s.back() == sep) parts.emplace_back();
  return parts;
}

inline std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

inline void expect_no_temporary_files(const fs::path& dir) {
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << "left over: " << e.path();
  }
}

// trajectory.csv: the exact header, `rows` samples on the grid t = k / rate, 27 finite numbers
// in every row (3 more for a sampled run, with `sensing`, and 4 more for the estimated loop), and no
// nan/inf text anywhere.
inline void expect_valid_trajectory(const std::string& csv, std::size_t rows, double rate, bool sampled = false,
                                    bool estimated = false) {
  EXPECT_EQ(lower(csv).find("nan"), std::string::npos);
  EXPECT_EQ(lower(csv).find("inf"), std::string::npos);
  ASSERT_FALSE(csv.empty());
  ASSERT_EQ(csv.back(), '\n');
  const auto lines = split(csv.substr(0, csv.size() - 1), '\n');
  ASSERT_GE(lines.size(), 1u);
  EXPECT_EQ(lines[0], std::string("t,q1,q2,dq1,dq2,x,y,theta,xo,yo,Fx,Fy,fx,fy,cx,cy,s1,s2,xi1,xi2,ud1,ud2,tau1,tau2,V,uv,z") +
                          (sampled ? ",s1_used,s2_used,frame_age" : "") + (estimated ? ",xo_hat,yo_hat,vxo_hat,vyo_hat" : ""));
  const std::size_t columns = 27 + (sampled ? 3 : 0) + (estimated ? 4 : 0);
  ASSERT_EQ(lines.size(), rows + 1) << "header plus one row per sample";
  int bad_rows = 0;
  for (std::size_t k = 1; k < lines.size() && bad_rows < 5; ++k) {
    const auto cells = split(lines[k], ',');
    bool ok = cells.size() == columns;
    EXPECT_EQ(cells.size(), columns) << "row " << k;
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
// where it means "none": empirical_l2_gain when w_energy = 0; a rendered camera's
// sensing.first_target_lost when no frame was lost to the detector, and its detection errors when no
// frame was found.
inline void expect_finite_json(const Json& j, const std::string& where, const Json& summary) {
  if (j.is_object()) {
    for (const auto& [k, v] : j.items()) expect_finite_json(v, where + "/" + k, summary);
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) expect_finite_json(j[i], where + "/" + std::to_string(i), summary);
  } else if (j.is_null()) {
    const auto count = [&](const char* pointer) {
      const Json::json_pointer p(pointer);
      return summary.contains(p) ? summary.at(p).get<double>() : -1.0;
    };
    if (where == "/sensing/first_target_lost") {
      EXPECT_EQ(count("/sensing/frames_target_lost"), 0) << "first_target_lost is null but frames were lost";
    } else if (where.size() > 9 && where.rfind("/camera/", 0) == 0 && where.find("_error_px") != std::string::npos) {
      EXPECT_EQ(count((where.substr(0, where.rfind('/')) + "/frames_found").c_str()), 0) << where;
    } else {
      EXPECT_EQ(where, "/empirical_l2_gain") << "null (perhaps a NaN) at " << where;
      EXPECT_EQ(summary.value("w_energy", -1.0), 0.0) << "empirical_l2_gain is null but w_energy is not 0";
    }
  } else if (j.is_number_float()) {
    EXPECT_TRUE(std::isfinite(j.get<double>())) << where;
  }
}

inline void expect_number_pair(const Json& j, const std::string& what) {
  ASSERT_TRUE(j.is_array()) << what;
  ASSERT_EQ(j.size(), 2u) << what;
  EXPECT_TRUE(j[0].is_number() && j[1].is_number()) << what;
}

// The fields of issue section 5, with their types.
inline void expect_summary_fields(const Json& s) {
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

inline Json read_summary(const fs::path& path) {
  const std::string text = read_text(path);
  EXPECT_EQ(lower(text).find("nan"), std::string::npos);
  EXPECT_EQ(lower(text).find("infinity"), std::string::npos);
  Json j = Json::parse(text, nullptr, false);
  EXPECT_FALSE(j.is_discarded()) << "summary.json is not JSON: " << path;
  return j.is_discarded() ? Json::object() : j;
}

inline bool has_event(const Json& summary, const std::string& kind) {
  if (!summary.contains("events")) return false;
  for (const Json& e : summary["events"]) {
    if (e.value("kind", "") == kind) return true;
  }
  return false;
}

}  // namespace visforce::cli_test
