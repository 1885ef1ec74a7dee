"""What margins and tune return: records of margins.json and tune.json (certify's are in
_certificate_results.py).

Each class is named as the C++ struct the file is written from (visforce/analysis/margins.hpp,
tune.hpp), and each field as the file's key, so the file format's description is the
reference of both. to_dict() gives the file's tree back, equal to the file read with json.load.
What the command line writes beside the JSON file is an attribute outside to_dict(): MarginsReport.map
(margins_map.csv), TuneResult.tuned (the tuned scenario's YAML) and TuneResult.tradeoff (tradeoff.csv).
Every record is frozen and pickles.
"""

import dataclasses
from typing import Any, Dict, List, Optional

import numpy as np

from ._certificate_results import ChainRegion
from ._record import Pair, Record, beside, complex_list, nested, short


# --- margins.json --------------------------------------------------------------------------------


@dataclasses.dataclass(frozen=True)
class Equilibrium(Record):
    """The sampled loop's equilibrium: q [rad], p_wc and p_wo [m], tau [N m], each a pair."""

    q: Optional[Pair] = None
    p_wc: Optional[Pair] = None
    p_wo: Optional[Pair] = None
    tau: Optional[Pair] = None


@dataclasses.dataclass(frozen=True)
class CameraMargin(Record):
    """The camera's side of the margins.

    Attributes:

    rate, latency
        Frames per second [Hz] and the latency [s].
    delay_margin, delay_margin_frames
        The largest latency that keeps ρ < 1, in seconds and in frames (None when there is none).
    reason
        Why there is no margin (absent, None, when there is one).
    """

    rate: Optional[float] = None
    latency: Optional[float] = None
    delay_margin: Optional[float] = None
    delay_margin_frames: Optional[float] = None
    reason: Optional[str] = None


@dataclasses.dataclass(frozen=True)
class ForceSensorMargin(Record):
    """The force sensor's side of the margins.

    Attributes:

    latency
        The latency [s].
    delay_margin
        The largest latency that keeps ρ < 1 [s] (None when there is none).
    reason
        Why there is no margin (absent, None, when there is one).
    """

    latency: Optional[float] = None
    delay_margin: Optional[float] = None
    reason: Optional[str] = None


@dataclasses.dataclass(frozen=True)
class ObserverSteadyState(Record):
    """The estimated loop's target observer at its steady state, as the monodromy uses it.

    Attributes:

    model, image
        Its motion model ("cv", "ca", ...) and image source ("frame" or "predicted").
    measurement_noise, process_noise
        Its noises (measurement [m]).
    depth
        ẑ_wo [m] (None: the camera's).
    frame_period
        The camera's period [s].
    gain, gain_frames
        Its steady-state gain, and the frames it takes to reach it.
    posterior_std
        The posterior's standard deviations.
    posterior_map_eigenvalues
        The eigenvalues of its posterior map (complex).
    p_hat, C_m, G_p, G_v
        Its linearisation.
    """

    model: Optional[str] = None
    image: Optional[str] = None
    measurement_noise: Optional[float] = None
    process_noise: Optional[float] = None
    depth: Optional[float] = None
    frame_period: Optional[float] = None
    gain: Optional[List[float]] = None
    gain_frames: Optional[int] = None
    posterior_std: Optional[List[float]] = None
    posterior_map_eigenvalues: Optional[List[complex]] = complex_list()
    p_hat: Optional[Any] = None
    C_m: Optional[List[float]] = None
    G_p: Optional[List[float]] = None
    G_v: Optional[List[float]] = None


@dataclasses.dataclass(frozen=True)
class MarginsReport(Record):
    """margins.json of `visforce margins`, as returned by visforce.margins (docs/margins.md).

    scenario: its name; visforce_version; equilibrium: the sampled loop's Equilibrium; period [s],
    period_ticks, period_frames: the loop's common period in controller ticks and camera frames;
    state_dimension: the monodromy's size; rho: its spectral radius, stable: rho < 1; decay_rate
    [1/s]; eigenvalues: the monodromy's (complex, by decreasing modulus); continuous_eigenvalues: the
    continuous loop's linearisation's [1/s]; camera: CameraMargin; force_sensor: ForceSensorMargin;
    control_rate [Hz] and control_rate_margin [Hz] (None with control_rate_reason); observer: the
    ObserverSteadyState of an estimated loop; resolved_scenario: the scenario as a dict.

    Beside the file: map, margins_map.csv's columns {"camera_rate" [Hz], "latency" [s], "rho"} as
    float64 arrays of its rows (rates outer, latencies inner, so rho.reshape(len(set(camera_rate)),
    -1) is the grid), rho NaN where the file's field is empty (no common period).
    """

    scenario: Optional[str] = None
    visforce_version: Optional[str] = None
    equilibrium: Optional[Equilibrium] = nested(Equilibrium)
    period: Optional[float] = None
    period_ticks: Optional[int] = None
    period_frames: Optional[int] = None
    state_dimension: Optional[int] = None
    rho: Optional[float] = None
    stable: Optional[bool] = None
    decay_rate: Optional[float] = None
    eigenvalues: Optional[List[complex]] = complex_list()
    continuous_eigenvalues: Optional[List[complex]] = complex_list()
    camera: Optional[CameraMargin] = nested(CameraMargin)
    force_sensor: Optional[ForceSensorMargin] = nested(ForceSensorMargin)
    control_rate: Optional[float] = None
    control_rate_margin: Optional[float] = None
    control_rate_reason: Optional[str] = None
    observer: Optional[ObserverSteadyState] = nested(ObserverSteadyState)
    resolved_scenario: Optional[Dict[str, Any]] = None
    map: Dict[str, np.ndarray] = beside(dict)

    def __repr__(self) -> str:
        cam = self.camera
        margin = short(cam.delay_margin) + " s" if cam and cam.delay_margin is not None else "none"
        return (
            f"<visforce.MarginsReport {self.scenario!r}: rho={short(self.rho)} "
            f"({'stable' if self.stable else 'unstable'}), camera delay margin {margin}>"
        )


@dataclasses.dataclass(frozen=True)
class ChainEquilibrium(Record):
    """The sampled loop's equilibrium on a URDF arm (visforce/analysis/chain_margins.hpp).

    Attributes:

    q, tau
        One entry per joint [rad or m], [N m].
    p_tool, p_cam, p_wo
        The tool's and the camera's origins and the target there [m], each a pair.
    manipulability
        sqrt(det(J_y J_y^T)) there [m^2].
    residual, gauss_newton_steps
        The task's residual [m] and the Gauss-Newton steps from q(0) that reached it.
    """

    q: Optional[List[float]] = None
    p_tool: Optional[Pair] = None
    p_cam: Optional[Pair] = None
    p_wo: Optional[Pair] = None
    tau: Optional[List[float]] = None
    manipulability: Optional[float] = None
    residual: Optional[float] = None
    gauss_newton_steps: Optional[int] = None


@dataclasses.dataclass(frozen=True)
class SelfMotion(Record):
    """The equilibria's manifold of a redundant arm, left out of the monodromy's eigenvalues.

    Attributes:

    dimension
        n - 2: the eigenvalues at 1 left out.
    basis
        An orthonormal basis of null J_y(q*), one list of n entries per direction.
    residual
        The largest entry of abs(Phi V - V) over that basis V (the finite differences' error).
    transversal_dimension
        The size of the quotient whose eigenvalues `eigenvalues` holds.
    """

    dimension: Optional[int] = None
    basis: Optional[List[List[float]]] = None
    residual: Optional[float] = None
    transversal_dimension: Optional[int] = None


@dataclasses.dataclass(frozen=True)
class ChainMarginsReport(MarginsReport):
    """margins.json of `visforce margins` on a URDF arm (arm.urdf), as visforce.margins returns it
    (docs/margins.md, "On a URDF arm"): MarginsReport's fields, with equilibrium a ChainEquilibrium
    and self_motion a SelfMotion.

    scenario, visforce_version, period, period_ticks, period_frames, camera, force_sensor,
    control_rate, control_rate_margin, control_rate_reason, observer, resolved_scenario and map are
    MarginsReport's; state_dimension is the whole monodromy's; rho, stable, decay_rate, eigenvalues
    and continuous_eigenvalues are those transversal to the self-motion (its eigenvalues at 1, and
    the continuous loop's zeros, left out).
    """

    equilibrium: Optional[ChainEquilibrium] = nested(ChainEquilibrium)
    self_motion: Optional[SelfMotion] = nested(SelfMotion)

    def __repr__(self) -> str:
        return super().__repr__().replace("<visforce.MarginsReport", "<visforce.ChainMarginsReport", 1)


@dataclasses.dataclass(frozen=True)
class SpatialEquilibrium(Record):
    """The sampled loop's equilibrium in three dimensions (visforce/analysis/spatial_margins.hpp):
    the target at rest, s = 0, reached by Gauss-Newton from initial.q.

    Attributes:

    q, tau
        One entry per joint [rad], [N m].
    p_tool, p_cam, p_o
        The tool's and the camera's origins and the target there [m], each (x, y, z) in the base frame.
    manipulability
        sqrt(det(J_y J_y^T)) there.
    residual, gauss_newton_steps
        The largest abs(s) there [N, px, 1] and the Gauss-Newton steps from initial.q that reached it.
    """

    q: Optional[List[float]] = None
    p_tool: Optional[List[float]] = None
    p_cam: Optional[List[float]] = None
    p_o: Optional[List[float]] = None
    tau: Optional[List[float]] = None
    manipulability: Optional[float] = None
    residual: Optional[float] = None
    gauss_newton_steps: Optional[int] = None


@dataclasses.dataclass(frozen=True)
class SpatialMarginsReport(MarginsReport):
    """margins.json of `visforce margins` of a three-dimensional scenario, as visforce.margins returns
    it (docs/three-d.md, "Margins"): MarginsReport's fields, with equilibrium a SpatialEquilibrium and
    self_motion a SelfMotion (n - 6 directions: one on a 7-joint arm).

    scenario, visforce_version, period, period_ticks, period_frames, camera, force_sensor,
    control_rate, control_rate_margin, control_rate_reason, observer (None: no observer in three
    dimensions yet), resolved_scenario and map are MarginsReport's; state_dimension is the whole
    monodromy's (two states per pending frame, which carries s_c); rho, stable, decay_rate,
    eigenvalues and continuous_eigenvalues are those transversal to the self-motion.
    """

    equilibrium: Optional[SpatialEquilibrium] = nested(SpatialEquilibrium)
    self_motion: Optional[SelfMotion] = nested(SelfMotion)

    def __repr__(self) -> str:
        return super().__repr__().replace("<visforce.MarginsReport", "<visforce.SpatialMarginsReport", 1)


# --- tune.json -----------------------------------------------------------------------------------


@dataclasses.dataclass(frozen=True)
class TuneBounds(Record):
    """The search's bounds (lo, hi) on every element of K_xi and K_p, and on K_Fc ("fixed" when
    K_Fc was not tuned; absent, None, for a continuous scenario's gamma objective)."""

    K_xi: Optional[Pair] = None
    K_p: Optional[Pair] = None
    K_Fc: Optional[Any] = None


@dataclasses.dataclass(frozen=True)
class TuneGains(Record):
    """One set of gains, before or after the search: K_xi, K_p (diagonals, one entry per joint), gamma_region (Theorem 2's
    γ over the region, None when not certifiable); with `sensing` or objective delay_margin also
    K_Fc, rho (the sampled loop's at its rates and latency) and camera_delay_margin [s] (None with
    camera_delay_margin_reason)."""

    K_xi: Optional[Pair] = None
    K_p: Optional[Pair] = None
    gamma_region: Optional[float] = None
    K_Fc: Optional[Pair] = None
    rho: Optional[float] = None
    camera_delay_margin: Optional[float] = None
    camera_delay_margin_reason: Optional[str] = None


@dataclasses.dataclass(frozen=True)
class ContinuousOptimum(Record):
    """The continuous loop's optimum when it was cut: its K_xi, K_p, K_Fc and the sampled loop's rho there
    (above analysis.rho_max)."""

    K_xi: Optional[Pair] = None
    K_p: Optional[Pair] = None
    K_Fc: Optional[Pair] = None
    rho: Optional[float] = None


@dataclasses.dataclass(frozen=True)
class MarginCost(Record):
    """What the stability margin rho <= rho_max cost. objective: "gamma_region" or
    "camera_delay_margin"; without_rho_max, with_rho_max: its value without the bound and with it;
    ratio: with_rho_max / without_rho_max (>= 1 for gamma, <= 1 for the delay margin)."""

    objective: Optional[str] = None
    without_rho_max: Optional[float] = None
    with_rho_max: Optional[float] = None
    ratio: Optional[float] = None


@dataclasses.dataclass(frozen=True)
class TuneResult(Record):
    """tune.json of `visforce tune`, as returned by visforce.tune.

    scenario: the scenario's name; loop: "known" or "unknown"; bounds: TuneBounds; region: on a URDF
    arm, the configurations searched (ChainRegion, certificate.json's; None on the two-link arm);
    before, after: TuneGains; evaluations: certificates computed. With `sensing` or objective delay_margin also:
    objective, certificate (what gamma certifies), gamma_bound (analysis.gamma), target_latency [s]
    and feasible; rho_max, the stability margin kept (analysis.rho_max), and margin_cost, what it
    cost (MarginCost); continuous_optimum_cut and continuous_optimum.

    Beside the file: tuned, the tuned Scenario (named <name>_tuned, the YAML file's), and tradeoff,
    tradeoff.csv's columns as numpy arrays (K_xi1, K_xi2, K_p1, K_p2 (K_xi1..K_xin, K_p1..K_pn on n
    joints), K_Fc1, K_Fc2, gamma, rho,
    delay_margin [s] as float64, NaN where the margin has no value; frontier as bool), or None for a
    scenario without `sensing` (the command line writes no tradeoff.csv then).
    """

    scenario: Optional[str] = None
    loop: Optional[str] = None
    bounds: Optional[TuneBounds] = nested(TuneBounds)
    region: Optional[ChainRegion] = nested(ChainRegion)
    before: Optional[TuneGains] = nested(TuneGains)
    after: Optional[TuneGains] = nested(TuneGains)
    evaluations: Optional[int] = None
    objective: Optional[str] = None
    certificate: Optional[str] = None
    gamma_bound: Optional[float] = None
    target_latency: Optional[float] = None
    feasible: Optional[bool] = None
    rho_max: Optional[float] = None
    margin_cost: Optional[MarginCost] = nested(MarginCost)
    continuous_optimum_cut: Optional[bool] = None
    continuous_optimum: Optional[ContinuousOptimum] = nested(ContinuousOptimum)
    tuned: Any = beside()
    tradeoff: Optional[Dict[str, np.ndarray]] = beside()

    def __repr__(self) -> str:
        b, a = self.before, self.after
        return (
            f"<visforce.TuneResult {self.scenario!r} ({self.loop} loop): gamma_region "
            f"{short(b.gamma_region if b else None)} -> {short(a.gamma_region if a else None)}, "
            f"K_xi={a.K_xi if a else None} K_p={a.K_p if a else None}>"
        )


# Named as users import them (visforce.Certificate), in help() and in pickles, like the compiled classes.
for _cls in list(globals().values()):
    if isinstance(_cls, type) and issubclass(_cls, Record) and _cls is not Record:
        _cls.__module__ = "visforce"
del _cls
