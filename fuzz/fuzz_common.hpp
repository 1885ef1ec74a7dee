#pragma once
// Shared by the fuzz targets: what counts as a finding, the scenario's round trip, and a scratch
// folder for the inputs that are files.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <typeinfo>
#include <unistd.h>

#include "visforce/io/scenario_file.hpp"

namespace visforce::fuzz {

/// A finding: printed, then abort(), which libFuzzer (or the replay) reports with the input.
[[noreturn]] inline void finding(const std::string& what) {
  std::fprintf(stderr, "finding: %s\n", what.c_str());
  std::abort();
}

/// Runs `f`. The exceptions the command line turns into exit 2 (bad input: ScenarioError,
/// std::invalid_argument) are expected outcomes; any other would make bad input an "internal
/// error" (exit 1): a finding. Nothing here touches a failing disk, so no I/O error is legitimate.
template <class F>
void expect_bad_input_only(F&& f) {
  try {
    f();
  } catch (const ScenarioError&) {
  } catch (const std::invalid_argument&) {
  } catch (const std::exception& e) {
    finding(std::string("bad input reported as an internal error: ") + typeid(e).name() + ": " + e.what());
  }
}

/// `--dump-scenario`'s promise: the dump of a scenario that loads loads to the same scenario (the
/// same resolved tree, and the same dump again).
inline void check_round_trip(const Scenario& sc) {
  const std::string yaml = scenario_to_yaml(sc);
  try {
    const Scenario back = load_scenario_text(yaml);
    if (scenario_to_json(back) != scenario_to_json(sc)) finding("the dump loads to another scenario:\n" + yaml);
    if (scenario_to_yaml(back) != yaml) finding("the dump's dump differs:\n" + yaml + "---\n" + scenario_to_yaml(back));
  } catch (const ScenarioError& e) {
    finding("the dump does not load: " + e.problems().front() + "\n" + yaml);
  } catch (const std::exception& e) {
    finding(std::string("the dump does not load: ") + e.what() + "\n" + yaml);
  }
}

/// Loads `text` (with `overrides`); when it loads, checks the round trip.
inline void load_and_round_trip(const std::string& text, const std::vector<std::string>& overrides = {}) {
  expect_bad_input_only([&] { check_round_trip(load_scenario_text(text, overrides)); });
}

/// A folder of this process under $TMPDIR (scripts/fuzz.sh points it into the build folder),
/// removed at exit.
inline const std::filesystem::path& scratch() {
  struct Dir {
    std::filesystem::path path;
    Dir() {
      const char* tmp = std::getenv("TMPDIR");
      std::string t = std::string(tmp && *tmp ? tmp : "/tmp") + "/visforce-fuzz-XXXXXX";
      if (!::mkdtemp(t.data())) {
        std::perror("mkdtemp");
        std::abort();
      }
      path = t;
    }
    ~Dir() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  static const Dir dir;
  return dir.path;
}

inline void write_file(const std::filesystem::path& path, std::string_view content) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(content.data(), static_cast<std::streamsize>(content.size()));
  if (!out) finding("cannot write the scratch file " + path.string());
}

/// Splits "--- NAME\n<content>--- NAME\n<content>..." into files by name (the run folder's input).
/// Text before the first marker is ignored.
inline std::map<std::string, std::string> split_files(std::string_view in) {
  std::map<std::string, std::string> files;
  std::string* current = nullptr;
  std::size_t pos = 0;
  while (pos < in.size()) {
    std::size_t nl = in.find('\n', pos);
    const std::size_t end = nl == std::string_view::npos ? in.size() : nl + 1;
    const std::string_view line = in.substr(pos, end - pos);
    if (line.substr(0, 4) == "--- ") {
      std::string name(line.substr(4));
      while (!name.empty() && (name.back() == '\n' || name.back() == '\r')) name.pop_back();
      current = &files[name];
    } else if (current) {
      current->append(line);
    }
    pos = end;
  }
  return files;
}

/// A text with every line indented by `spaces` (a section embedded into a base scenario).
inline std::string indented(std::string_view text, int spaces) {
  std::string out, pad(static_cast<std::size_t>(spaces), ' ');
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t nl = text.find('\n', pos);
    const std::size_t end = nl == std::string_view::npos ? text.size() : nl + 1;
    out += pad;
    out.append(text.substr(pos, end - pos));
    pos = end;
  }
  if (!out.empty() && out.back() != '\n') out += '\n';
  return out;
}

/// scenarios/observer_30hz.yaml without its comments and its sensing section, the controller's
/// section last: a valid base for the targets that embed one section.
inline constexpr const char* kBaseWithoutSensing = R"(name: fuzz_base
wall:
  stiffness: [200.0, 0.0]
  rest_point: [0.39, 0.0]
target:
  motion: line
  position: [0.3, 0.3]
  velocity: [0.0, 0.05]
  interval: [0.0, 2.0]
initial:
  q: [1.5707963267948966, -1.5707963267948966]
simulation:
  duration: 5.0
  output_rate: 1000
analysis:
  eps_xi: [2.0, 2.0]
  eps_s: [0.25, 0.01]
  gamma: 5.54
  region:
    q1: [1.4, 1.7]
    q2: [-1.7, -1.05]
    n: [61, 131]
controller:
  desired_force: 18.0
  K_xi: [5.0, 5.0]
  K_p: [80.0, 40.0]
  K_Fc: [0.5, 0.015]
  target_velocity: estimated
  image: predicted
)";

/// The sensing section the base has in scenarios/observer_30hz.yaml (the predicted image needs one).
inline constexpr const char* kBaseSensing = R"(sensing:
  control_rate: 1000
  camera:
    rate: 30
    latency: 0.033
)";

}  // namespace visforce::fuzz
