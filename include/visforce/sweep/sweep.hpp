#pragma once
// Parameter sweeps: many closed-loop runs of one base scenario with some keys varied over a grid
// and/or drawn at random, run in parallel, resumable, and splittable into shards for a cluster.
// The sweep file and its draws are in sweep_spec.hpp, running and merging in sweep_run.hpp.
#include "visforce/sweep/sweep_run.hpp"
#include "visforce/sweep/sweep_spec.hpp"
