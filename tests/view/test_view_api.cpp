// The viewer's API answers what the command line computes: a run's payload holds trajectory.csv's
// numbers, a bad value gets the validator's lines, the margins are visforce margins' and the limits
// are checked before any work.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "visforce/analysis/margins.hpp"
#include "visforce/config.hpp"
#include "visforce/io/output.hpp"
#include "visforce/io/scenario_file.hpp"
#include "visforce/run/run_scenario.hpp"
#include "view/view_test_paths.hpp"
#include "visforce/view/view_api.hpp"

namespace visforce::view {
namespace {

using json = nlohmann::ordered_json;

using test::scenario_path;

struct Payload {
  json header;
  const char* data = nullptr;
  std::size_t bytes = 0;
};

// Reads the payload's layout as docs/viewer.md states it, independently of the writer.
Payload parse(const std::string& body) {
  Payload p;
  EXPECT_EQ(body.substr(0, 8), "VFVIEW01");
  std::uint32_t length = 0;
  std::memcpy(&length, body.data() + 8, 4);
  p.header = json::parse(body.substr(12, length));
  EXPECT_EQ((12 + length) % 8, 0u) << "the columns start 8-byte aligned";
  p.data = body.data() + 12 + length;
  p.bytes = body.size() - 12 - length;
  return p;
}

double value(const Payload& p, std::size_t column, std::size_t row) {
  double v;
  const std::size_t rows = p.header["rows"].get<std::size_t>();
  std::memcpy(&v, p.data + 8 * (column * rows + row), 8);
  return v;
}

TEST(ViewApi, ARunsPayloadHoldsTheNumbersTrajectoryCsvReadsBackAs) {
  const ViewApi api(scenario_path("camera_30hz"));
  const Reply reply = api.run(R"({"set": ["controller.K_p=[60,40]", "simulation.duration=2"]})");
  ASSERT_EQ(reply.status, 200) << reply.body;
  EXPECT_EQ(reply.content_type, "application/octet-stream");
  const Payload p = parse(reply.body);

  // The same scenario through the command line's loader and run, and its trajectory.csv as text.
  const Scenario sc = load_scenario_file(scenario_path("camera_30hz"), {"controller.K_p=[60,40]", "simulation.duration=2"});
  const RunResult run = run_scenario(sc);
  const std::vector<std::string> names = trajectory_columns(run.simulation);
  EXPECT_EQ(p.header["columns"].get<std::vector<std::string>>(), names);
  const std::size_t rows = run.simulation.samples.size();
  ASSERT_EQ(p.header["rows"].get<std::size_t>(), rows);
  EXPECT_EQ(p.bytes, 8 * rows * names.size());
  EXPECT_EQ(p.header["status"], "ok");
  EXPECT_EQ(p.header["yaml"], scenario_to_yaml(sc));
  EXPECT_EQ(p.header["summary"]["scenario"], "camera_30hz");

  const std::string csv = trajectory_csv(run.simulation);
  std::size_t at = csv.find('\n') + 1;
  for (std::size_t k = 0; k < rows; ++k) {
    for (std::size_t c = 0; c < names.size(); ++c) {
      char* end = nullptr;
      const double text = std::strtod(csv.c_str() + at, &end);
      at = static_cast<std::size_t>(end - csv.c_str()) + 1;  // past ',' or '\n'
      const double sent = value(p, c, k);
      // Bit for bit: 17 significant digits read back exactly.
      ASSERT_EQ(std::memcmp(&text, &sent, 8), 0) << names[c] << " at row " << k << ": " << text << " vs " << sent;
    }
  }
}

TEST(ViewApi, ABadValueGetsTheValidatorsLines) {
  const ViewApi api(scenario_path("camera_30hz"));
  const std::vector<std::string> sets{"controller.K_p=[-1,40]", "sensing.camera.rate=0"};
  std::vector<std::string> expected;
  try {
    load_scenario_file(scenario_path("camera_30hz"), sets);
    FAIL() << "the loader took the bad values";
  } catch (const ScenarioError& e) {
    expected = e.problems();
  }
  ASSERT_FALSE(expected.empty());
  for (const auto& route : {&ViewApi::run, &ViewApi::validate, &ViewApi::margins, &ViewApi::certify}) {
    const Reply reply = (api.*route)(json{{"set", sets}}.dump());
    EXPECT_EQ(reply.status, 400);
    EXPECT_EQ(json::parse(reply.body)["problems"].get<std::vector<std::string>>(), expected) << reply.body;
  }
}

TEST(ViewApi, AMalformedRequestIsRefusedByWhatItBreaks) {
  ViewLimits limits;
  limits.max_request_bytes = 200;
  limits.max_overrides = 2;
  const ViewApi api(scenario_path("paper_stability"), {}, limits);
  const auto problems = [&](const std::string& body) {
    const Reply r = api.validate(body);
    EXPECT_EQ(r.status, 400) << body;
    const json answer = json::parse(r.body);
    std::string all;
    for (const auto& line : answer["problems"]) all += line.get<std::string>() + "\n";
    return all;
  };
  EXPECT_NE(problems("{not json").find("request: must be a JSON object"), std::string::npos);
  EXPECT_NE(problems("[1, 2]").find("request: must be a JSON object"), std::string::npos);
  EXPECT_NE(problems(R"({"sets": []})").find("request.sets: unknown key"), std::string::npos);
  EXPECT_NE(problems(R"({"set": "controller.K_p=[1,1]"})").find("request.set: must be a list"), std::string::npos);
  EXPECT_NE(problems(R"({"set": [3]})").find("request.set[0]: must be a \"KEY=VALUE\" string"), std::string::npos);
  EXPECT_NE(problems(R"({"set": ["a=1", "b=2", "c=3"]})").find("request.set: 3 entries: must be at most 2"),
            std::string::npos);
  EXPECT_NE(problems(std::string(201, ' ')).find("request: 201 bytes: must be at most 200"), std::string::npos);
  EXPECT_NE(problems(R"({"set": ["no_equals_sign"]})").find("no_equals_sign"), std::string::npos);
  // Bytes that are not UTF-8 are not JSON.
  EXPECT_NE(problems("{\"set\": [\"controller.K_p=\xff\xfe\"]}").find("request: must be a JSON object"), std::string::npos);
  // An empty body is no override: the file's scenario.
  EXPECT_EQ(api.validate("").status, 200);
}

TEST(ViewApi, TheLimitsAreCheckedBeforeTheRun) {
  ViewLimits limits;
  limits.max_duration = 20;
  limits.max_payload_bytes = 1'000'000;
  const ViewApi api(scenario_path("paper_stability"), {}, limits);
  Reply r = api.run(R"({"set": ["simulation.duration=30"]})");
  ASSERT_EQ(r.status, 400);
  EXPECT_NE(r.body.find("simulation.duration = 30: the viewer runs at most 20 s"), std::string::npos) << r.body;
  // 10 s at 1 kHz, 27 columns: 2.16 MB > 1 MB.
  r = api.run("");
  ASSERT_EQ(r.status, 400);
  EXPECT_NE(r.body.find("exceed the viewer's 1 MB: lower the output rate or the duration"), std::string::npos) << r.body;
  // 100 Hz output: 0.22 MB.
  EXPECT_EQ(api.run(R"({"set": ["simulation.output_rate=100"]})").status, 200);
}

TEST(ViewApi, TheMarginsAreVisforceMarginsAtTheOperatingPoint) {
  const ViewApi api(scenario_path("camera_30hz"));
  const Reply r = api.margins(R"({"set": ["sensing.camera.latency=0.02"]})");
  ASSERT_EQ(r.status, 200) << r.body;
  const json m = json::parse(r.body);
  const MarginsReport report = margins(load_scenario_file(scenario_path("camera_30hz"), {"sensing.camera.latency=0.02"}));
  EXPECT_EQ(m["rho"].get<double>(), report.at_operating_point.rho);
  EXPECT_EQ(m["decay_rate"].get<double>(), report.at_operating_point.decay_rate);
  ASSERT_TRUE(report.camera.value);
  EXPECT_EQ(m["camera_delay_margin"].get<double>(), *report.camera.value);
  EXPECT_TRUE(m["stable"].get<bool>());
  // A latency beyond the margin: ρ ≥ 1, by the margin's definition.
  const json beyond = json::parse(api.margins(json{{"set", {"sensing.camera.latency=" + std::to_string(*report.camera.value + 0.01)}}}.dump()).body);
  EXPECT_GE(beyond["rho"].get<double>(), 1.0);
  // The continuous loop has no sampling to have margins of.
  EXPECT_EQ(ViewApi(scenario_path("paper_stability")).margins("").body, R"({"sampled":false})");
}

TEST(ViewApi, TheCertificateFollowsGammaAcrossTheRunsGammaMin) {
  // Theorem 2 holds for the file's γ = 5.54; no γ below the least one along the run can hold.
  const ViewApi api(scenario_path("camera_30hz"));
  const json holds = json::parse(api.certify("").body);
  EXPECT_TRUE(holds["holds"].get<bool>()) << holds.dump();
  const double gamma_min = holds["certificate"]["loops"]["known"]["gamma_min_trajectory"].get<double>();
  ASSERT_LT(gamma_min, 5.54);
  const json fails = json::parse(api.certify(json{{"set", {"analysis.gamma=" + std::to_string(0.5 * gamma_min)}}}.dump()).body);
  EXPECT_FALSE(fails["holds"].get<bool>()) << fails.dump();
}

TEST(ViewApi, EveryControlIsAKeyTheValidatorTakesAcrossItsRange) {
  for (const char* name : {"camera_30hz", "paper_stability", "observer_30hz"}) {
    const ViewApi api(scenario_path(name));
    const json s = json::parse(api.scenario().body);
    EXPECT_EQ(s["yaml"], scenario_to_yaml(load_scenario_file(scenario_path(name))));
    ASSERT_FALSE(s["controls"].empty());
    for (const json& c : s["controls"]) {
      const std::string key = c["key"];
      EXPECT_LE(c["min"].get<double>(), c["value"].get<double>()) << key;
      EXPECT_GE(c["max"].get<double>(), c["value"].get<double>()) << key;
      // Its own value changes nothing.
      const Reply same = api.validate(json{{"set", {key + "=" + c["value"].dump()}}}.dump());
      ASSERT_EQ(same.status, 200) << key << ": " << same.body;
      EXPECT_EQ(json::parse(same.body)["yaml"], s["yaml"]) << key;
      for (const char* end : {"min", "max"}) {
        const Reply r = api.validate(json{{"set", {key + "=" + c[end].dump()}}}.dump());
        EXPECT_EQ(r.status, 200) << name << ": " << key << " at its " << end << ": " << r.body;
      }
    }
  }
}

TEST(ViewApi, ScenariosThePageDoesNotDrawAreRefusedAtStart) {
  EXPECT_THROW(ViewApi(scenario_path("panda_wall")), std::invalid_argument);
  EXPECT_THROW(ViewApi(scenario_path("camera_30hz"), {"controller.K_p=[-1,1]"}), ScenarioError);
}

}  // namespace
}  // namespace visforce::view

namespace visforce::view {
namespace {

using test::scenario_path;

// The frame the page shows is the one the detector saw: rendered again from a frame's pose, its
// red disc's centroid is the run's detected centroid of that frame.
TEST(ViewApiFrame, AFramesImageIsTheOneItsDetectionCameFrom) {
  if (!VISFORCE_HAS_VISION) GTEST_SKIP() << "built without the vision layer";
  const ViewApi api(scenario_path("vision_30hz"));
  const Reply run = api.run(R"({"set": ["simulation.duration=0.5"]})");
  if (run.status == 503) GTEST_SKIP() << "no GL context here: " << run.body;
  ASSERT_EQ(run.status, 200) << run.body;
  const Payload p = parse(run.body);
  const json& f = p.header["camera_frames"];
  ASSERT_GE(f["t"].size(), 10u);
  for (const std::size_t i : {std::size_t{0}, std::size_t{7}, f["t"].size() - 1}) {
    ASSERT_EQ(f["found"][i], 1) << i;
    const Reply frame = api.frame(json{{"q", {f["q1"][i], f["q2"][i]}}, {"p_wo", {f["xo"][i], f["yo"][i]}}}.dump());
    ASSERT_EQ(frame.status, 200) << frame.body;
    ASSERT_EQ(frame.body.substr(0, 8), "VFFRAME1");
    std::uint32_t size[2];
    std::memcpy(size, frame.body.data() + 8, 8);
    EXPECT_EQ(size[0], 640u);
    EXPECT_EQ(size[1], 480u);
    ASSERT_EQ(frame.body.size(), 16 + 3 * std::size_t{size[0]} * size[1]);
    // The red pixels' centroid, as a reader of the image finds it (red well above green and blue).
    double su = 0, sv = 0, n = 0;
    for (std::uint32_t v = 0; v < size[1]; ++v) {
      for (std::uint32_t u = 0; u < size[0]; ++u) {
        const auto* px = reinterpret_cast<const unsigned char*>(frame.body.data() + 16 + 3 * (v * size[0] + u));
        if (px[0] > 128 && px[1] < 100 && px[2] < 100) {
          su += u;
          sv += v;
          n += 1;
        }
      }
    }
    ASSERT_GT(n, 20) << "no red disc in frame " << i;
    // 0.5 px: the detector thresholds the same pixels but weighs its own mask (docs/vision.md),
    // and the centroid of pixel centres against its sub-pixel one.
    EXPECT_NEAR(su / n, f["u"][i].get<double>(), 0.5) << i;
    EXPECT_NEAR(sv / n, f["v"][i].get<double>(), 0.5) << i;
  }
  // A bad pose is refused by what it breaks.
  const Reply bad = api.frame(R"({"q": [1], "p_wo": "x"})");
  EXPECT_EQ(bad.status, 400);
  EXPECT_NE(bad.body.find("request.q: must be a list of two finite numbers"), std::string::npos) << bad.body;
  EXPECT_NE(bad.body.find("request.p_wo: must be a list of two finite numbers"), std::string::npos) << bad.body;
}

}  // namespace
}  // namespace visforce::view

namespace visforce::view {
namespace {

using test::scenario_path;

// Hostile requests: each refused with 400 and a line naming what it breaks, and nothing run. The
// loader's own table is tests/cli/test_cli_bad_input.cpp's; these are what a request adds (any
// text in a value, values YAML reads as special numbers, sizes at the limits).
struct HostileRequest {
  const char* description;
  std::vector<std::string> sets;
  const char* message;
};

void PrintTo(const HostileRequest& h, std::ostream* os) { *os << h.description; }

class ViewApiHostile : public ::testing::TestWithParam<HostileRequest> {};

TEST_P(ViewApiHostile, IsRefusedByWhatItBreaks) {
  static const ViewApi api(scenario_path("camera_30hz"));
  for (const auto& route : {&ViewApi::run, &ViewApi::validate, &ViewApi::margins, &ViewApi::map, &ViewApi::certify}) {
    const Reply r = (api.*route)(json{{"set", GetParam().sets}}.dump());
    EXPECT_EQ(r.status, 400) << r.body;
    EXPECT_NE(r.body.find(GetParam().message), std::string::npos) << r.body;
  }
}

const HostileRequest kHostile[] = {
    {"nan_duration", {"simulation.duration=.nan"}, "simulation.duration"},
    {"infinite_duration", {"simulation.duration=.inf"}, "simulation.duration"},
    {"huge_output_rate", {"simulation.output_rate=1e300"}, "simulation.output_rate"},
    {"nested_value", {"controller.K_p=[[[[[[1]]]]]]"}, "controller.K_p"},
    {"mapping_for_a_number", {"controller.desired_force={a: 1}"}, "controller.desired_force"},
    {"unknown_section", {"shell.command=rm -rf /"}, "shell: unknown key"},
    {"empty_key", {"=1"}, "not a key path"},
    {"yaml_alias_bomb", {"controller.K_p=&a [*a, *a]"}, "controller.K_p"},
    {"long_value", {"controller.K_p=[" + std::string(20000, '9') + ",1]"}, "controller.K_p"},
};

INSTANTIATE_TEST_SUITE_P(Table, ViewApiHostile, ::testing::ValuesIn(kHostile),
                         [](const auto& info) { return std::string(info.param.description); });

}  // namespace
}  // namespace visforce::view

namespace visforce::view {
namespace {

using test::scenario_path;

// A run of a page's session that a later generation of the same session has overtaken is not run;
// other sessions and requests without one are not affected.
TEST(ViewApiSession, ALaterGenerationSupersedesAnEarlierOne) {
  const ViewApi api(scenario_path("camera_30hz"));
  const auto run = [&](const json& extra) {
    json body{{"set", {"simulation.duration=0.2"}}};
    body.update(extra);
    return api.run(body.dump()).status;
  };
  EXPECT_EQ(run({{"session", "page-a"}, {"generation", 5}}), 200);
  EXPECT_EQ(run({{"session", "page-a"}, {"generation", 3}}), 409);  // older than the 5 seen
  EXPECT_EQ(run({{"session", "page-a"}, {"generation", 5}}), 200);  // the same generation again
  EXPECT_EQ(run({{"session", "page-b"}, {"generation", 1}}), 200);  // another page
  EXPECT_EQ(run(json::object()), 200);                             // no session
  const Reply bad = api.run(R"({"session": "page-a", "generation": -1})");
  EXPECT_EQ(bad.status, 400);
  EXPECT_NE(bad.body.find("request.session, request.generation"), std::string::npos) << bad.body;
  EXPECT_EQ(api.run(R"({"session": "page-c"})").status, 400);
}

}  // namespace
}  // namespace visforce::view
