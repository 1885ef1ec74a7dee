#pragma once
// The values of a run, private to the sweep layer: its grid point's values, the middle of a random
// key's law (for validation), and the overrides they become.
#include <cstddef>
#include <string>
#include <vector>

#include "visforce/sweep/sweep_spec.hpp"

namespace visforce::sweep_detail {

/// Appends the grid values of grid point `point`, the last key fastest.
void grid_values(const SweepSpec& spec, std::size_t point, std::vector<std::string>& out);

/// The value a random key takes while the grid points are validated: the middle of its law.
double representative(const SweepRandomKey& key);

/// The `--set` overrides of a run: the fills, then key=value for the grid keys and the random keys,
/// `values` in that order (as sweep_run_values gives them).
std::vector<std::string> overrides_for(const SweepSpec& spec, const std::vector<std::string>& values);

}  // namespace visforce::sweep_detail
