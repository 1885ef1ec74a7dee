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
      : AssumptionMonitor(singular_det, wall_surface, contact, result.events, result.status) {}
  /// The same for any result that keeps its events and status; `penetration` names the penetration
  /// x0 − x in contact_lost's detail (the three-dimensional wall's is nᵀ(p_w − p_t)).
  AssumptionMonitor(double singular_det, double wall_surface, const char* contact, std::vector<Event>& events,
                    RunStatus& status, const char* penetration = "x0 - x")
      : singular_det_(singular_det),
        x0_(wall_surface),
        contact_(contact),
        penetration_(penetration),
        events_(events),
        status_(status) {}

  /// Assumption 1 (|det J_p| >= singular_det), contact with the wall, the target in the image.
  void watch(const LoopSample& s);
  /// The same from the values: `singular` is |det J_p| or, on a chain, √det(J_y J_yᵀ), named by
  /// `measure`; `x` the contact point's X_w.
  void watch(double t, double singular, const char* measure, bool in_contact, double x, bool in_image, const Vec2& f);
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
  const char* penetration_;
  std::vector<Event>& events_;
  RunStatus& status_;
  bool singular_ = false, lost_contact_ = false, outside_ = false;
};

/// The ends of the segments a run is integrated over: every breakpoint of the target motion and the
/// disturbance in (0, duration), and the duration, sorted and distinct. A step never crosses one.
std::vector<double> segment_ends(const PlantParameters& plant, double duration);

}  // namespace visforce
