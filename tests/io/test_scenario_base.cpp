// `base:` in scenario files (src/io/scenario_base.cpp): chains of bases merged under the file's own
// keys, compared with hand-written fully expanded files through their dumps; relative paths from a
// file in another folder; every refusal; the overrides after the merge; the text loaders.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include "io/scenario_texts.hpp"
#include "visforce/io/scenario_file.hpp"

namespace {

namespace fs = std::filesystem;
using visforce::load_scenario_file;
using visforce::load_scenario_text;
using visforce::resolve_scenario_bases;
using visforce::scenario_to_yaml;
using visforce::ScenarioError;
using namespace visforce::test;

// A folder of this test alone (ctest runs each test as a process of its own, maybe in parallel).
class ScenarioBase : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) / ("scenario_base_" + std::to_string(::getpid()) + "_" +
                                             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& relative, const std::string& text) const {
    const fs::path p = dir_ / relative;
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  std::string dump_of(const std::string& relative, const std::vector<std::string>& overrides = {}) const {
    return scenario_to_yaml(load_scenario_file((dir_ / relative).string(), overrides));
  }
  // The one problem loading `relative` reports; empty (and a failure) when it loads.
  std::string refusal(const std::string& relative, const std::vector<std::string>& overrides = {}) const {
    try {
      load_scenario_file((dir_ / relative).string(), overrides);
    } catch (const ScenarioError& e) {
      EXPECT_EQ(e.problems().size(), 1u) << joined(e.problems());
      return e.problems().front();
    }
    ADD_FAILURE() << relative << " loaded";
    return {};
  }

  fs::path dir_;
};

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// kMinimal with a region, so that a nested map (analysis.region) can be merged key by key.
const std::string kBase = kMinimal + R"(analysis:
  gamma: 5.0
  region:
    q1: [1.0, 1.4]
    q2: [-1.2, -0.8]
    n: [5, 7]
)";

// kBase with each (find, replace) applied in turn: a hand-written expansion.
std::string edited(std::string text, const std::vector<std::pair<std::string, std::string>>& edits) {
  for (const auto& [find, replace] : edits) text = mutate(text, find, replace);
  return text;
}

// --- chains against their expansions --------------------------------------------------------

TEST_F(ScenarioBase, TwoLevelChainMergesMapsKeyByKeyAndReplacesLists) {
  write("base.yaml", kBase);
  write("child.yaml", R"(base: base.yaml
name: child
controller:
  K_p: [5.0]           # a list replaces the base's whole, so one element is one element
analysis:
  region:
    n: [9, 11]         # the region's other keys stay the base's
sensing:
  control_rate: 500
)");
  // K_p of one element is refused: the replaced list is the file's, not an element-wise merge.
  EXPECT_TRUE(has_problem(std::vector<std::string>{refusal("child.yaml")}, "controller.K_p", "list of 2"));

  write("child.yaml", R"(base: base.yaml
name: child
controller:
  K_p: [5.0, 2.5]
analysis:
  region:
    n: [9, 11]
sensing:
  control_rate: 500
)");
  write("expanded.yaml", edited(kBase, {{"name: minimal", "name: child"},
                                        {"K_p: [1.0, 0.1]", "K_p: [5.0, 2.5]"},
                                        {"n: [5, 7]", "n: [9, 11]"}}) +
                             "sensing:\n  control_rate: 500\n");
  EXPECT_EQ(dump_of("child.yaml"), dump_of("expanded.yaml"));
}

TEST_F(ScenarioBase, ThreeLevelChainResolvesEachRelativeBaseAgainstItsOwnFile) {
  // top/child.yaml -> ../middle.yaml -> lib/base.yaml: the last is relative to middle.yaml's
  // folder, not to the child's (from top/, lib/base.yaml does not exist).
  write("lib/base.yaml", kBase);
  write("middle.yaml", R"(base: lib/base.yaml
name: middle
wall:
  stiffness: [300.0, 0.0]
controller:
  K_xi: [0.2, 0.2]
)");
  write("top/child.yaml", R"(base: ../middle.yaml
name: child
controller:
  K_xi: [0.3, 0.3]     # over the middle's, which was over the base's
  desired_force: 12.0
)");
  write("expanded.yaml", edited(kBase, {{"name: minimal", "name: child"},
                                        {"stiffness: [150.0, 0.0]", "stiffness: [300.0, 0.0]"},
                                        {"K_xi: [0.1, 0.1]", "K_xi: [0.3, 0.3]"},
                                        {"desired_force: 10.0", "desired_force: 12.0"}}));
  EXPECT_EQ(dump_of("top/child.yaml"), dump_of("expanded.yaml"));
  // The same chain named by an absolute path.
  write("abs.yaml", "base: " + (dir_ / "top/child.yaml").string() + "\nname: child\n");
  EXPECT_EQ(dump_of("abs.yaml"), dump_of("expanded.yaml"));
}

TEST_F(ScenarioBase, NullRemovesTheBasesKeySoTheDefaultApplies) {
  write("base.yaml", mutate(kBase, "  velocity: [0.0, 0.05]\n", "  velocity: [0.0, 0.05]\n  interval: [0.5, 2.0]\n"));
  write("child.yaml", R"(base: base.yaml
name: child
target:
  motion: sine
  velocity: ~
  interval:
  amplitude: [0.0, 0.02]
  frequency: 0.5
analysis:
  region: ~          # the whole region: its default again
)");
  const std::string sine = "  motion: sine\n  position: [0.3, 0.1]\n  amplitude: [0.0, 0.02]\n  frequency: 0.5\n";
  std::string expanded = mutate(kBase, "name: minimal", "name: child");
  expanded = mutate(expanded, "  motion: line\n  position: [0.3, 0.1]\n  velocity: [0.0, 0.05]\n", sine);
  expanded = expanded.substr(0, expanded.find("  region:\n"));
  write("expanded.yaml", expanded);
  EXPECT_EQ(dump_of("child.yaml"), dump_of("expanded.yaml"));

  // A required key removed is missing, named as in a file without a base.
  write("no_velocity.yaml", "base: base.yaml\nname: c\ntarget:\n  velocity: ~\n");
  EXPECT_TRUE(contains(refusal("no_velocity.yaml"), "target.velocity: missing (required)"));
}

TEST_F(ScenarioBase, TheNameIsNeverInherited) {
  write("base.yaml", kBase);
  write("child.yaml", "base: base.yaml\ncontroller:\n  desired_force: 12.0\n");
  EXPECT_EQ(refusal("child.yaml"),
            "name: missing (required: a file with a base names its own output folder, the base's name is not "
            "inherited)");
}

TEST_F(ScenarioBase, ANullBaseIsNoBase) {
  write("child.yaml", "base: ~\n" + kBase);
  write("expanded.yaml", kBase);
  EXPECT_EQ(dump_of("child.yaml"), dump_of("expanded.yaml"));
}

// --- the dump, the overrides and the text loaders --------------------------------------------

TEST_F(ScenarioBase, TheDumpIsTheResolvedScenarioWithoutBase) {
  write("base.yaml", kBase);
  write("child.yaml", "base: base.yaml\nname: child\n");
  const std::string dump = dump_of("child.yaml");
  const YAML::Node tree = YAML::Load(dump);
  EXPECT_FALSE(tree["base"]) << dump;
  EXPECT_EQ(tree["name"].as<std::string>(), "child");
  EXPECT_EQ(tree["wall"]["stiffness"][0].as<double>(), 150.0);
  EXPECT_EQ(scenario_to_yaml(load_scenario_text(dump)), dump);  // and it loads back to itself
}

TEST_F(ScenarioBase, OverridesApplyAfterTheBase) {
  write("base.yaml", kBase);
  write("child.yaml", "base: base.yaml\nname: child\ncontroller:\n  K_p: [5.0, 2.5]\n");
  // arm.masses is the base's alone: an element of it can be set only once the base is merged. And
  // the override wins over the child's own K_p.
  const std::string dump = dump_of("child.yaml", {"arm.masses[1]=4", "controller.K_p=[7, 3]"});
  write("expanded.yaml", edited(kBase, {{"name: minimal", "name: child"},
                                        {"masses: [2.0, 3.0]", "masses: [2.0, 4.0]"},
                                        {"K_p: [1.0, 0.1]", "K_p: [7.0, 3.0]"}}));
  EXPECT_EQ(dump, dump_of("expanded.yaml"));

  const std::string p = refusal("child.yaml", {"base=other.yaml"});
  EXPECT_TRUE(contains(p, "--set base = other.yaml") && contains(p, "cannot be overridden")) << p;
}

TEST_F(ScenarioBase, ATextNamesABaseOnlyWithAFolderToResolveItAgainst) {
  const std::string absolute = write("base.yaml", kBase);
  // Not even an absolute path: a text (the fuzz target's input) reads no file.
  for (const std::string& b : {std::string("base.yaml"), absolute}) {
    const auto problems = problems_of("base: " + b + "\nname: t\n");
    ASSERT_EQ(problems.size(), 1u) << joined(problems);
    EXPECT_EQ(problems[0], "base = " + b +
                               " (in the scenario text): a scenario given as text has no folder to resolve a base "
                               "against; load it from a file");
  }
  write("expanded.yaml", mutate(kBase, "name: minimal", "name: t"));
  EXPECT_EQ(scenario_to_yaml(load_scenario_text("base: base.yaml\nname: t\n", {}, dir_)), dump_of("expanded.yaml"));
}

TEST_F(ScenarioBase, ResolvedTextLoadsToTheFilesScenario) {
  // Without a base the text is returned as written, byte for byte.
  EXPECT_EQ(resolve_scenario_bases(kBase, (dir_ / "x.yaml").string()), kBase);
  EXPECT_EQ(resolve_scenario_bases("a: [1, 2", (dir_ / "x.yaml").string()), "a: [1, 2");

  write("base.yaml", kBase);
  const std::string child = write("child.yaml", "base: base.yaml\nname: child\narm:\n  masses: [2.5, 3.0]\n");
  const std::string text = resolve_scenario_bases("base: base.yaml\nname: child\narm:\n  masses: [2.5, 3.0]\n", child);
  EXPECT_FALSE(YAML::Load(text)["base"]) << text;
  EXPECT_EQ(scenario_to_yaml(load_scenario_text(text)), dump_of("child.yaml"));

  // A quoted number stays a quoted string through the merged text, and is refused the same way.
  write("quoted.yaml", mutate(kBase, "desired_force: 10.0", "desired_force: \"10.0\""));
  const std::string q = write("q_child.yaml", "base: quoted.yaml\nname: q\n");
  const std::string from_file = refusal("q_child.yaml");
  EXPECT_TRUE(contains(from_file, "not a quoted string")) << from_file;
  const std::string merged = resolve_scenario_bases("base: quoted.yaml\nname: q\n", q);
  EXPECT_EQ(problems_of(merged), std::vector<std::string>{from_file});
}

// --- refusals: each names base, its value, the files and the rule ------------------------------

TEST_F(ScenarioBase, AMissingBaseNamesTheFileAndWhoReferencedIt) {
  write("a.yaml", "base: sub/b.yaml\nname: a\n");
  write("sub/b.yaml", "base: missing.yaml\nname: b\n");
  const std::string a = (dir_ / "a.yaml").string(), b = (dir_ / "sub/b.yaml").string();
  EXPECT_EQ(refusal("a.yaml"), "base = missing.yaml (in " + b + ", the base of " + a + "): " +
                                   (dir_ / "sub/missing.yaml").string() +
                                   " cannot be read (no such file, or no permission)");
  fs::create_directories(dir_ / "folder.yaml");
  write("c.yaml", "base: folder.yaml\nname: c\n");
  EXPECT_TRUE(contains(refusal("c.yaml"), "folder.yaml cannot be read"));
}

TEST_F(ScenarioBase, ABaseThatIsNotAScenarioNamesTheFile) {
  write("broken.yaml", "name: broken\nwall: [1, 2\n");
  write("a.yaml", "base: broken.yaml\nname: a\n");
  const std::string p = refusal("a.yaml");
  EXPECT_TRUE(contains(p, "base = broken.yaml (in " + (dir_ / "a.yaml").string() + "): " +
                              (dir_ / "broken.yaml").string() + " is not valid YAML: ") &&
              contains(p, "(line "))
      << p;
  write("list.yaml", "- 1\n- 2\n");
  write("b.yaml", "base: list.yaml\nname: b\n");
  EXPECT_EQ(refusal("b.yaml"), "base = list.yaml (in " + (dir_ / "b.yaml").string() + "): " +
                                   (dir_ / "list.yaml").string() + " = [1, 2]: must be a scenario, a map of keys");
  // An empty base is an empty map: the child alone must then be a whole scenario.
  write("empty.yaml", "");
  write("c.yaml", "base: empty.yaml\n" + kBase);
  write("expanded.yaml", kBase);
  EXPECT_EQ(dump_of("c.yaml"), dump_of("expanded.yaml"));
}

TEST_F(ScenarioBase, ACycleNamesTheChain) {
  write("a.yaml", "base: sub/b.yaml\nname: a\n");
  write("sub/b.yaml", "base: ../a.yaml\nname: b\n");
  const std::string a = (dir_ / "a.yaml").string(), b = (dir_ / "sub/b.yaml").string();
  EXPECT_EQ(refusal("a.yaml"), "base = ../a.yaml (in " + b + ", the base of " + a + "): a cycle of bases: " + a +
                                   " -> " + b + " -> " + a + " (a scenario cannot inherit from itself)");
  write("self.yaml", "base: ./self.yaml\nname: s\n");
  const std::string s = (dir_ / "self.yaml").string();
  EXPECT_EQ(refusal("self.yaml"), "base = ./self.yaml (in " + s + "): a cycle of bases: " + s + " -> " + s +
                                      " (a scenario cannot inherit from itself)");
}

TEST_F(ScenarioBase, ABaseThatIsNotAStringIsRefused) {
  const std::string rule =
      ": must be a string, the path of the scenario file to inherit from (relative to the folder of the file that "
      "names it, or absolute)";
  const std::string a = (dir_ / "a.yaml").string();
  write("a.yaml", "base: [x.yaml]\nname: a\n");
  EXPECT_EQ(refusal("a.yaml"), "base = [x.yaml] (in " + a + ")" + rule);
  write("a.yaml", "base: {file: x.yaml}\nname: a\n");
  EXPECT_EQ(refusal("a.yaml"), "base = {file: x.yaml} (in " + a + ")" + rule);
  write("a.yaml", "base: \"\"\nname: a\n");
  EXPECT_EQ(refusal("a.yaml"), "base =  (in " + a + ")" + rule);
  write("a.yaml", "base: x.yaml\nbase: y.yaml\nname: a\n");
  EXPECT_EQ(refusal("a.yaml"), "base = x.yaml (in " + a + "): given more than once (each key may appear only once)");
  write("a.yaml", "base: ~\nbase: y.yaml\nname: a\n");
  EXPECT_EQ(refusal("a.yaml"), "base = null (in " + a + "): given more than once (each key may appear only once)");
}

TEST_F(ScenarioBase, AChainDeeperThanTheLimitIsRefused) {
  // f0.yaml -> f1.yaml -> ... -> fN.yaml: 16 bases beyond the first file load, 17 do not.
  const auto chain = [&](int bases) {
    for (int i = 0; i < bases; ++i) {
      const std::string n = std::to_string(i);
      write("f" + n + ".yaml", "base: f" + std::to_string(i + 1) + ".yaml\nname: f" + n + "\n");
    }
    write("f" + std::to_string(bases) + ".yaml", kBase);
  };
  chain(16);
  write("expanded.yaml", mutate(kBase, "name: minimal", "name: f0"));
  EXPECT_EQ(dump_of("f0.yaml"), dump_of("expanded.yaml"));
  chain(17);
  const std::string p = refusal("f0.yaml");
  EXPECT_TRUE(contains(p, "base = f17.yaml (in " + (dir_ / "f16.yaml").string()) &&
              contains(p, "more than 16 bases deep (" + (dir_ / "f0.yaml").string() + " -> ") &&
              contains(p, "a chain of bases may hold at most 16 files beyond the first"))
      << p;
}

// --- the shipped scenarios that inherit --------------------------------------------------------

TEST(ShippedScenarioBases, EachIsItsBasePlusItsOwnKeys) {
  // Independently of the merge: the base with the child's own keys given as overrides.
  const std::string s = source_dir() + "/scenarios/";
  const auto dump = [&](const std::string& file, const std::vector<std::string>& sets = {}) {
    return scenario_to_yaml(load_scenario_file(s + file, sets));
  };
  const std::vector<std::string> camera = {"name=camera_30hz", "sensing.control_rate=1000", "sensing.camera.rate=30",
                                           "sensing.camera.latency=0.033"};
  EXPECT_EQ(dump("camera_30hz.yaml"), dump("paper_l2_gain_a.yaml", camera));
  std::vector<std::string> observer = camera;
  observer.insert(observer.end(), {"name=observer_30hz", "controller.target_velocity=estimated",
                                   "controller.image=predicted", "controller.observer.model=cv"});
  EXPECT_EQ(dump("observer_30hz.yaml"), dump("paper_l2_gain_a.yaml", observer));
  std::vector<std::string> vision = camera;
  vision.insert(vision.end(), {"name=vision_30hz", "camera.source=rendered", "camera.image_size=[640, 480]"});
  EXPECT_EQ(dump("vision_30hz.yaml"), dump("paper_l2_gain_a.yaml", vision));
}

}  // namespace
