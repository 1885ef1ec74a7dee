// `--set KEY=VALUE` (the input is the whole assignment) on a valid base scenario: refused as bad
// input, or the overridden scenario loads and round-trips through `--dump-scenario`.
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace visforce::fuzz;
  static const std::string base = std::string(kBaseSensing) + kBaseWithoutSensing;
  load_and_round_trip(base, {std::string(reinterpret_cast<const char*>(data), size)});
  return 0;
}
