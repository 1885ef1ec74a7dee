#pragma once
// The one watch over a run's assumptions, whatever the plant: the analytic one (simulation.hpp) and
// MuJoCo's report the same events, with the same rules, through it.
#include <string>
#include <vector>

#include "visforce/sim/closed_loop.hpp"
#include "visforce/sim/events.hpp"
#include "visforce/sim/simulation.hpp"

namespace visforce {

/// Whether every quantity of a sample that the analysis uses, and the observer's estimate (zero
/// without one), is finite.
bool sample_finite(const LoopSample& s);

/// Adds events to a run's result and keeps its status: an assumption that starts to hold is reported
/// once, when it starts (not at every sample while it holds).
class AssumptionMonitor {
 public:
  /// `wall_surface`: x0 of the wall [m]; `contact`: how contact_lost's detail names the contact.
  AssumptionMonitor(double singular_det, double wall_surface, const char* contact, SimulationResult& result)
      : singular_det_(singular_det), x0_(wall_surface), contact_(contact), r_(result) {}

  /// Assumption 1 (|det J_p| >= singular_det), contact with the wall, the target in the image.
  void watch(const LoopSample& s);
  /// An event that breaks an assumption; the run goes on.
  void note(double t, EventKind kind, std::string detail);
  /// An event that stops the run.
  void fail(double t, EventKind kind, std::string detail);

 private:
  template <class Detail>
  void flag(bool now_bad, bool& was_bad, double t, EventKind kind, Detail detail) {
    if (now_bad && !was_bad) note(t, kind, detail());
    was_bad = now_bad;
  }

  double singular_det_, x0_;
  const char* contact_;
  SimulationResult& r_;
  bool singular_ = false, lost_contact_ = false, outside_ = false;
};

/// The ends of the segments a run is integrated over: every breakpoint of the target motion and the
/// disturbance in (0, duration), and the duration, sorted and distinct. A step never crosses one.
std::vector<double> segment_ends(const PlantParameters& plant, double duration);

}  // namespace visforce
