// The scenario file (`visforce run|validate|certify FILE`): any text either is refused as bad
// input, or loads and its `--dump-scenario` YAML loads back to the same scenario. The text is
// loaded as text, which refuses a `base:` (it has no folder): no input reads a file, whatever it names.
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  visforce::fuzz::load_and_round_trip(std::string(reinterpret_cast<const char*>(data), size));
  return 0;
}
