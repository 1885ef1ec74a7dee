#pragma once
// Seeded configurations over the analysis region of the paper's arm (test_dissipation.cpp,
// test_two_channel.cpp).
#include <random>
#include <vector>

#include "visforce/core/types.hpp"

namespace visforce::test {

inline std::vector<Vec2> random_configurations(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> q1(-3.1, 3.1), q2(-2.9, -0.25);
  std::vector<Vec2> qs;
  for (int i = 0; i < n; ++i) qs.emplace_back(q1(rng), q2(rng));
  return qs;
}

}  // namespace visforce::test
