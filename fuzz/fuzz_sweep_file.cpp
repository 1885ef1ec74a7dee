// The sweep file (`visforce sweep FILE`), written as sweeps/fuzz.yaml beside a copy of the
// repository's scenarios/ (its base is ../scenarios/NAME.yaml): refused as bad input, or it loads
// and every run's values (checked at its first, middle and last run) are one per varied key.
// Loading validates every grid point (a scenario each, about 5 ms under the sanitizers): a grid of
// more than 64 points is work in proportion, not a hang, and is skipped.
#include <yaml-cpp/yaml.h>

#include "fuzz_common.hpp"
#include "visforce/sweep/sweep_spec.hpp"

namespace {

std::size_t grid_points(const std::string& text) {
  try {
    const YAML::Node grid = YAML::Load(text)["grid"];
    std::size_t points = 1;
    if (grid.IsMap()) {
      for (const auto& kv : grid) {
        points *= kv.second.IsSequence() ? std::max<std::size_t>(kv.second.size(), 1) : 1;
        if (points > 64) break;  // before it can overflow
      }
    }
    return points;
  } catch (const std::exception&) {
    return 1;  // not YAML, or not a map: load_sweep_file refuses it at once
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fs = std::filesystem;
  using namespace visforce;
  static const fs::path file = [] {
    const fs::path dir = fuzz::scratch() / "sweep";
    fs::create_directories(dir / "sweeps");
    fs::copy(fs::path(VISFORCE_SOURCE_DIR) / "scenarios", dir / "scenarios");
    return dir / "sweeps" / "fuzz.yaml";
  }();
  const std::string text(reinterpret_cast<const char*>(data), size);
  if (grid_points(text) > 64) return 0;
  fuzz::write_file(file, text);
  fuzz::expect_bad_input_only([&] {
    const SweepSpec spec = load_sweep_file(file.string());
    if (spec.run_count() == 0) fuzz::finding("a sweep of no runs loaded");
    for (const std::size_t i : {std::size_t{0}, spec.run_count() / 2, spec.run_count() - 1}) {
      if (sweep_run_values(spec, i).size() != spec.grid.size() + spec.random.size()) {
        fuzz::finding("run " + std::to_string(i) + " does not have one value per varied key");
      }
    }
  });
  return 0;
}
