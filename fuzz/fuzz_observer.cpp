// The `controller.observer` section (the input is its body) in a valid base scenario of the
// estimated loop: refused as bad input, or loads and round-trips through `--dump-scenario`.
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace visforce::fuzz;
  const std::string_view body(reinterpret_cast<const char*>(data), size);
  load_and_round_trip(std::string(kBaseSensing) + kBaseWithoutSensing + "  observer:\n" + indented(body, 4));
  return 0;
}
