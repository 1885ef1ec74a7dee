// The sweep file (`visforce sweep FILE`), written as sweeps/fuzz.yaml beside a copy of the
// repository's scenarios/ (its base is ../scenarios/NAME.yaml): refused as bad input, or it loads
// and every run's values (checked at its first, middle and last run) are one per varied key.
#include "fuzz_common.hpp"
#include "visforce/sweep/sweep_spec.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fs = std::filesystem;
  using namespace visforce;
  static const fs::path file = [] {
    const fs::path dir = fuzz::scratch() / "sweep";
    fs::create_directories(dir / "sweeps");
    fs::copy(fs::path(VISFORCE_SOURCE_DIR) / "scenarios", dir / "scenarios");
    return dir / "sweeps" / "fuzz.yaml";
  }();
  fuzz::write_file(file, std::string_view(reinterpret_cast<const char*>(data), size));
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
