// The draws of a sweep and the values each run takes.
#include "sweep/draws.hpp"

#include <cmath>
#include <numbers>

#include "core/format.hpp"

namespace visforce {
namespace sweep_detail {

void grid_values(const SweepSpec& spec, std::size_t point, std::vector<std::string>& out) {
  std::vector<std::size_t> digits(spec.grid.size());
  for (std::size_t k = spec.grid.size(); k-- > 0;) {
    const std::size_t n = spec.grid[k].values.size();
    digits[k] = point % n;
    point /= n;
  }
  for (std::size_t k = 0; k < spec.grid.size(); ++k) out.push_back(spec.grid[k].values[digits[k]]);
}

double representative(const SweepRandomKey& k) {
  switch (k.distribution) {
    case SweepDistribution::uniform:
      return 0.5 * (k.a + k.b);
    case SweepDistribution::normal:
      return k.a;
    case SweepDistribution::log_uniform:
      return std::sqrt(k.a * k.b);
  }
  return k.a;
}

std::vector<std::string> overrides_for(const SweepSpec& spec, const std::vector<std::string>& values) {
  std::vector<std::string> o = spec.fills;
  std::size_t i = 0;
  for (const auto& g : spec.grid) o.push_back(g.key + "=" + values[i++]);
  for (const auto& r : spec.random) o.push_back(r.key + "=" + values[i++]);
  return o;
}

}  // namespace sweep_detail

namespace {
std::mt19937_64 seeded(std::uint64_t seed, std::uint64_t index) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(index), static_cast<std::uint32_t>(index >> 32)};
  return std::mt19937_64(seq);
}
}  // namespace

SweepRandom::SweepRandom(std::uint64_t seed, std::uint64_t index) : generator_(seeded(seed, index)) {}

double SweepRandom::uniform01() {
  // The top 53 bits: every double in [0, 1) on the grid 2^-53, equally likely.
  return static_cast<double>(generator_() >> 11) * 0x1p-53;
}

double SweepRandom::draw(SweepDistribution d, double a, double b) {
  switch (d) {
    case SweepDistribution::uniform:
      return a + (b - a) * uniform01();
    case SweepDistribution::normal: {
      // Box–Muller from two uniforms; u1 in (0, 1] so that the logarithm is finite.
      const double u1 = 1.0 - uniform01(), u2 = uniform01();
      return a + b * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
    }
    case SweepDistribution::log_uniform: {
      const double la = std::log(a), lb = std::log(b);
      return std::exp(la + (lb - la) * uniform01());
    }
  }
  return a;
}

std::vector<std::string> sweep_run_values(const SweepSpec& spec, std::size_t index) {
  std::vector<std::string> values;
  values.reserve(spec.grid.size() + spec.random.size());
  sweep_detail::grid_values(spec, index / spec.runs_per_point, values);
  SweepRandom rng(spec.seed, index);
  for (const auto& rk : spec.random) values.push_back(format_exact(rng.draw(rk.distribution, rk.a, rk.b)));
  return values;
}

}  // namespace visforce
