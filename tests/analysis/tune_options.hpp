#pragma once
// The tune tests' small searches (test_tune.cpp, test_tune_chain.cpp): they check what tune promises
// (bounds, constraints, never worse than the start), not how far a long search gets.
#include "visforce/analysis/tune.hpp"

namespace visforce::test {

inline TuneOptions small_tune(TuneObjective objective, TargetVelocity loop, int global_evaluations, int local_evaluations) {
  TuneOptions o;
  o.objective = objective;
  o.loop = loop;
  o.global_evaluations = global_evaluations;
  o.local_evaluations = local_evaluations;
  return o;
}

}  // namespace visforce::test
