// A request's body to visforce view's API (POST /api/run, /api/validate, ...): refused as bad input
// (ScenarioError), or its overrides load on the base scenario, round-trip through --dump-scenario,
// and the run's limits are checked without a crash. Runs nothing: the run is the loop's, fuzzed
// through the scenario targets.
#include "fuzz_common.hpp"
#include "visforce/view/view_request.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace visforce::fuzz;
  static const std::string base = std::string(kBaseSensing) + kBaseWithoutSensing;
  visforce::view::ViewLimits limits;
  limits.max_request_bytes = 4096;
  limits.max_overrides = 16;
  expect_bad_input_only([&] {
    const std::string_view body(reinterpret_cast<const char*>(data), size);
    const visforce::Scenario sc = visforce::load_scenario_text(base, visforce::view::request_overrides(body, limits));
    check_round_trip(sc);
    visforce::view::check_run_limits(sc, limits);
  });
  return 0;
}
