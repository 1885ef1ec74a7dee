// The monodromy of the sampled loop linearised at its equilibrium: the exact map of the linear
// periodic system over one period of the sampling pattern (docs/margins.md).
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "analysis/monodromy_of.hpp"
#include "core/format.hpp"
#include "visforce/analysis/margins.hpp"

namespace visforce {

SamplingPeriod sampling_period(const SensingOptions& s) {
  check(s);
  // The fewest ticks N (P = N / control_rate <= 1 s) that hold a whole number of frames.
  const auto max_ticks = static_cast<std::uint64_t>(std::floor(s.control_rate + 1e-9));
  for (std::uint64_t n = 1; n <= std::max<std::uint64_t>(max_ticks, 1); ++n) {
    const double frames = static_cast<double>(n) * s.camera.rate / s.control_rate;
    if (std::abs(frames - std::round(frames)) <= 1e-9 * std::max(1.0, frames) && std::round(frames) >= 1) {
      return {static_cast<double>(n) / s.control_rate, n, static_cast<std::uint64_t>(std::llround(frames))};
    }
  }
  throw std::invalid_argument("sensing.camera.rate = " + format_shortest(s.camera.rate) + " Hz and sensing.control_rate = " +
                              format_shortest(s.control_rate) +
                              " Hz: no common period of at most 1 s (the rates must be commensurate to 1e-9)");
}

Monodromy monodromy(const SampledLinearisation& L, const SensingOptions& s) {
  Monodromy out = analysis_detail::monodromy_of(L, s);
  analysis_detail::set_spectrum(out, analysis_detail::by_modulus(out.Phi));
  return out;
}

Monodromy monodromy(const Scenario& sc) {
  if (!sc.sensing) throw std::invalid_argument("sensing: the monodromy is of the sampled loop; the scenario has no sensing section");
  return monodromy(linearise_sampled_loop(sc), *sc.sensing);
}

}  // namespace visforce
