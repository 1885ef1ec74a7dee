"""What certify returns: records of certificate.json, for the two-link arm (Certificate) and for a
URDF arm (ChainCertificate).

Each class is named as the C++ struct the file is written from (visforce/analysis/certify.hpp,
visforce/chain/chain_certify.hpp), and each field as the file's key, so the file format's
description is the reference of both. to_dict() gives the file's tree back, equal to the file read
with json.load. Every record is frozen and pickles.
"""

import dataclasses
from typing import List, Optional

from ._record import Pair, Record, nested, short


# --- certificate.json ----------------------------------------------------------------------------


@dataclasses.dataclass(frozen=True)
class Inequality32(Record):
    """(32) for one run: ∫‖z‖² ≤ γ² ∫‖w‖² + 2 V(x(0)), at the scenario's γ or else the region's
    certified γ. gamma: that γ; lhs: ∫‖z‖² dt; rhs: its right side; holds: lhs <= rhs."""

    gamma: Optional[float] = None
    lhs: Optional[float] = None
    rhs: Optional[float] = None
    holds: Optional[bool] = None


@dataclasses.dataclass(frozen=True)
class WorstCaseProbe(Record):
    """One run of the worst-case search: a sine of `frequency` [Hz] on `channel` ("target" or
    "force"), the L2 `gain` it reached and the run's `status`."""

    frequency: Optional[float] = None
    channel: Optional[str] = None
    gain: Optional[float] = None
    status: Optional[str] = None


@dataclasses.dataclass(frozen=True)
class _RunAndSearch(Record):
    # The fields a loop's certificate has whatever the arm: its run's L2 figures and (32), and the
    # worst-case search (each subclass's docstring describes them).
    empirical_l2_gain: Optional[float] = None
    z_energy: Optional[float] = None
    w_energy: Optional[float] = None
    V_initial: Optional[float] = None
    inequality_32: Optional[Inequality32] = nested(Inequality32)
    worst_case_lower_bound: Optional[float] = None
    worst_case_frequency: Optional[float] = None
    worst_case_channel: Optional[str] = None
    band: Optional[List[Optional[float]]] = None
    worst_case_probes: Optional[List[WorstCaseProbe]] = nested(WorstCaseProbe, many=True)


@dataclasses.dataclass(frozen=True)
class LoopCertificate(_RunAndSearch):
    """Theorems 1 and 2 for one loop (known or unknown ṗ_wo): along the scenario's run (the fields
    ending in _trajectory) and over analysis.region (the fields ending in _region).

    Attributes:

    run_status
        The run's status: "ok", "assumption_violated" or "failed".
    K_positive_definite
        Whether the gain matrix K of Theorem 1 is positive definite.
    gamma_min_trajectory, gamma_min_region
        The least γ for which P(γ) (31) is positive semidefinite at every point (None when some
        point has none).
    gamma_min_certifiable_trajectory, gamma_min_certifiable_region
        The same over the points that have one.
    P_min_eig_trajectory, P_min_eig_region
        The least eigenvalue of P at the scenario's γ (None without analysis.gamma).
    P_min_q_trajectory, P_min_q_region
        Where that eigenvalue is least [rad].
    holds_trajectory, holds_region
        Whether P(γ) ⪰ 0 throughout (None without analysis.gamma).
    min_abs_det_J_trajectory, min_abs_det_J_region
        The least absolute determinant of J_p [m²].
    gamma_worst_q_trajectory
        Where γ is worst along the run [rad].
    worst_q_region
        Where γ is worst in the region, or where no γ is [rad].
    region_points_used, region_points_excluded, region_points_not_certifiable
        The region grid's points used, excluded as near-singular, and without a γ.
    trajectory_points_not_certifiable
        The run's samples without a γ.
    empirical_l2_gain
        sqrt(∫‖z‖² / ∫‖w‖²) of the run.
    z_energy, w_energy
        ∫‖z‖² dt and ∫‖w‖² dt of the run.
    V_initial
        V(x(0)) of (23) [J].
    inequality_32
        (32) for the run, an Inequality32.
    worst_case_lower_bound, worst_case_frequency, worst_case_channel
        The worst-case search's lower bound on the L2 gain, and the frequency [Hz] and channel of
        the sine that reached it (None when the search was skipped).
    band
        [worst_case_lower_bound, gamma_min_region].
    worst_case_probes
        Every run of the search, WorstCaseProbe records (empty when it was skipped).
    """

    run_status: Optional[str] = None
    K_positive_definite: Optional[bool] = None
    gamma_min_trajectory: Optional[float] = None
    gamma_min_certifiable_trajectory: Optional[float] = None
    P_min_eig_trajectory: Optional[float] = None
    P_min_q_trajectory: Optional[Pair] = None
    holds_trajectory: Optional[bool] = None
    min_abs_det_J_trajectory: Optional[float] = None
    gamma_worst_q_trajectory: Optional[Pair] = None
    gamma_min_region: Optional[float] = None
    gamma_min_certifiable_region: Optional[float] = None
    P_min_eig_region: Optional[float] = None
    P_min_q_region: Optional[Pair] = None
    holds_region: Optional[bool] = None
    min_abs_det_J_region: Optional[float] = None
    worst_q_region: Optional[Pair] = None
    region_points_used: Optional[int] = None
    region_points_excluded: Optional[int] = None
    region_points_not_certifiable: Optional[int] = None
    trajectory_points_not_certifiable: Optional[int] = None


@dataclasses.dataclass(frozen=True)
class CertificateLoops(Record):
    """The two loops of certificate.json's "loops": `known` (the paper's (21)) and `unknown` (ṗ_wo = 0)."""

    known: Optional[LoopCertificate] = nested(LoopCertificate)
    unknown: Optional[LoopCertificate] = nested(LoopCertificate)


@dataclasses.dataclass(frozen=True)
class EstimatedBound(Record):
    """The estimated loop's bound for its run: lhs = ∫‖z‖² ≤ rhs = 2(V(0) − V(T)) + γ_w² ∫‖w‖² +
    γ_e² ∫e_v,y².

    Attributes:

    gamma_w, gamma_e
        The gains on w and on e_v,y.
    lhs, rhs
        The two sides.
    storage_term, w_term, e_term
        The three terms of rhs.
    rhs_without_V_final
        rhs with V(T) dropped.
    holds
        lhs <= rhs.
    covers_run
        Whether P(γ_w, γ_e) ⪰ 0 along the run too.
    """

    gamma_w: Optional[float] = None
    gamma_e: Optional[float] = None
    lhs: Optional[float] = None
    storage_term: Optional[float] = None
    w_term: Optional[float] = None
    e_term: Optional[float] = None
    rhs: Optional[float] = None
    rhs_without_V_final: Optional[float] = None
    holds: Optional[bool] = None
    covers_run: Optional[bool] = None


@dataclasses.dataclass(frozen=True)
class EstimatedLoopCertificate(Record):
    """The estimated loop's two-channel inequality (docs/observer.md), with the observer's velocity
    error e_v,y as a second input.

    Attributes:

    certificate
        What the inequality certifies, in words.
    not_covered
        What it does not cover, one line each.
    gamma_w, gamma_w_source
        The gain on w, and "given" or how it was chosen.
    gamma_e_region, gamma_e_trajectory
        The least γ_e over the region and along the run (None where some point has none).
    gamma_e_certifiable_region
        The same over the region's points that have one.
    worst_q_region
        Where γ_e is worst, or where none is [rad].
    region_points_used, region_points_excluded, region_points_not_certifiable
        As in LoopCertificate.
    trajectory_points_not_certifiable
        As in LoopCertificate.
    run_status, empirical_l2_gain, z_energy, w_energy, V_initial
        As in LoopCertificate, for the estimated loop's run.
    e_energy, velocity_error_energy
        ∫e_v,y² dt and ∫‖e_v‖² dt.
    V_final
        V(x(T)) [J].
    bound
        The inequality for the run, an EstimatedBound (None without a γ_e).
    """

    certificate: Optional[str] = None
    not_covered: Optional[List[str]] = None
    gamma_w: Optional[float] = None
    gamma_w_source: Optional[str] = None
    gamma_e_region: Optional[float] = None
    gamma_e_certifiable_region: Optional[float] = None
    worst_q_region: Optional[Pair] = None
    region_points_used: Optional[int] = None
    region_points_excluded: Optional[int] = None
    region_points_not_certifiable: Optional[int] = None
    gamma_e_trajectory: Optional[float] = None
    trajectory_points_not_certifiable: Optional[int] = None
    run_status: Optional[str] = None
    empirical_l2_gain: Optional[float] = None
    z_energy: Optional[float] = None
    w_energy: Optional[float] = None
    e_energy: Optional[float] = None
    velocity_error_energy: Optional[float] = None
    V_initial: Optional[float] = None
    V_final: Optional[float] = None
    bound: Optional[EstimatedBound] = nested(EstimatedBound)


@dataclasses.dataclass(frozen=True)
class Certificate(Record):
    """certificate.json of `visforce certify`, as returned by visforce.certify.

    scenario: the scenario's name; gamma: its analysis.gamma (None when not given);
    loops: the known and unknown loops (CertificateLoops of LoopCertificate);
    estimated: the estimated loop's EstimatedLoopCertificate.
    """

    scenario: Optional[str] = None
    gamma: Optional[float] = None
    loops: Optional[CertificateLoops] = nested(CertificateLoops)
    estimated: Optional[EstimatedLoopCertificate] = nested(EstimatedLoopCertificate)

    def __repr__(self) -> str:
        parts = [f"gamma={short(self.gamma)}"]
        for name in ("known", "unknown"):
            loop = getattr(self.loops, name, None) if self.loops else None
            if loop is not None:
                parts.append(
                    f"{name}: gamma_min_region={short(loop.gamma_min_region)} holds_region={short(loop.holds_region)}"
                )
        if self.estimated is not None:
            parts.append(f"estimated: gamma_e_region={short(self.estimated.gamma_e_region)}")
        return f"<visforce.Certificate {self.scenario!r}: " + ", ".join(parts) + ">"


@dataclasses.dataclass(frozen=True)
class ChainLoopCertificate(_RunAndSearch):
    """Theorems 1 and 2 for one loop on a URDF arm (`visforce certify` of an arm.urdf scenario):
    along its run (the fields ending in _trajectory) and over the seeded sample of
    analysis.region.joints (those ending in _region).
    The fields are LoopCertificate's, with a configuration as a list of one angle per joint.

    Attributes:

    run_status, K_positive_definite
        The run's status; whether K = blockdiag(K_ξ, K_p) ≻ 0 (Theorem 1).
    gamma_min_trajectory, gamma_min_region
        The smallest γ that holds at every configuration of the set (None when one has none).
    gamma_min_certifiable_trajectory, gamma_min_certifiable_region
        The same over the configurations that have one.
    gamma_worst_q_trajectory, gamma_worst_q_region
        Where γ is worst [rad].
    P_min_eig_trajectory, P_min_eig_region
        The least eigenvalue of P at the scenario's γ (None without analysis.gamma).
    P_min_q_trajectory, P_min_q_region
        Where that eigenvalue is least [rad].
    holds_trajectory, holds_region
        Whether P(γ) ⪰ 0 throughout (None without analysis.gamma).
    min_manipulability_trajectory, min_manipulability_region
        The least √det(J_y J_yᵀ) over the set [m²].
    trajectory_points_used, trajectory_points_excluded, trajectory_points_not_certifiable
        The run's samples used, excluded as near-singular, and without a γ.
    region_points_used, region_points_excluded, region_points_not_certifiable
        The same for the sampled configurations.
    empirical_l2_gain, z_energy, w_energy, V_initial, inequality_32
        As LoopCertificate's.
    worst_case_lower_bound, worst_case_frequency, worst_case_channel, band, worst_case_probes
        The worst-case search on the chain, as LoopCertificate's.
    """

    run_status: Optional[str] = None
    K_positive_definite: Optional[bool] = None
    gamma_min_trajectory: Optional[float] = None
    gamma_min_certifiable_trajectory: Optional[float] = None
    gamma_worst_q_trajectory: Optional[List[float]] = None
    P_min_eig_trajectory: Optional[float] = None
    P_min_q_trajectory: Optional[List[float]] = None
    holds_trajectory: Optional[bool] = None
    min_manipulability_trajectory: Optional[float] = None
    trajectory_points_used: Optional[int] = None
    trajectory_points_excluded: Optional[int] = None
    trajectory_points_not_certifiable: Optional[int] = None
    gamma_min_region: Optional[float] = None
    gamma_min_certifiable_region: Optional[float] = None
    gamma_worst_q_region: Optional[List[float]] = None
    P_min_eig_region: Optional[float] = None
    P_min_q_region: Optional[List[float]] = None
    holds_region: Optional[bool] = None
    min_manipulability_region: Optional[float] = None
    region_points_used: Optional[int] = None
    region_points_excluded: Optional[int] = None
    region_points_not_certifiable: Optional[int] = None


@dataclasses.dataclass(frozen=True)
class ChainRegion(Record):
    """The configurations a URDF arm's certificate samples: `kind` (a seeded uniform sample),
    `joints` (the box, one [lo, hi] per joint), `samples`, `seed`, and `min_manipulability` (below
    it a configuration is excluded)."""

    kind: Optional[str] = None
    joints: Optional[List[List[float]]] = None
    samples: Optional[int] = None
    seed: Optional[int] = None
    min_manipulability: Optional[float] = None


@dataclasses.dataclass(frozen=True)
class ChainCertificateLoops(Record):
    """The two loops of a URDF arm's certificate: `known` and `unknown`, ChainLoopCertificate."""

    known: Optional[ChainLoopCertificate] = nested(ChainLoopCertificate)
    unknown: Optional[ChainLoopCertificate] = nested(ChainLoopCertificate)


@dataclasses.dataclass(frozen=True)
class ChainCertificate(Record):
    """certificate.json of `visforce certify` on a URDF arm, as visforce.certify returns it for a
    scenario with arm.urdf: scenario, gamma, region (ChainRegion), loops (ChainCertificateLoops),
    estimated (the EstimatedLoopCertificate of the estimated loop, its configurations lists of n), and
    not_covered, what the certificate does not cover."""

    scenario: Optional[str] = None
    gamma: Optional[float] = None
    region: Optional[ChainRegion] = nested(ChainRegion)
    loops: Optional[ChainCertificateLoops] = nested(ChainCertificateLoops)
    estimated: Optional[EstimatedLoopCertificate] = nested(EstimatedLoopCertificate)
    not_covered: Optional[List[str]] = None

    def __repr__(self) -> str:
        parts = [f"gamma={short(self.gamma)}"]
        for name in ("known", "unknown"):
            loop = getattr(self.loops, name, None) if self.loops else None
            if loop is not None:
                parts.append(
                    f"{name}: gamma_min_region={short(loop.gamma_min_region)} holds_region={short(loop.holds_region)}"
                )
        return f"<visforce.ChainCertificate {self.scenario!r}: " + ", ".join(parts) + ">"


# Named as users import them (visforce.Certificate), in help() and in pickles, like the compiled classes.
for _cls in list(globals().values()):
    if isinstance(_cls, type) and issubclass(_cls, Record) and _cls is not Record:
        _cls.__module__ = "visforce"
del _cls


class SpatialCertificate:
    """certificate.json of a three-dimensional scenario (visforce/analysis/spatial_certify.hpp,
    docs/three-d.md#certify): the known loop's verdict, the joint box searched, and per loop
    ("known", "unknown") Lemma 1's residual, the largest u^T nu, gamma_min and min eig P along the
    run, the run's L2 bound, and the search's least min eig P over the box. to_dict() equals the file
    read with json.load; table is what `visforce certify` prints."""

    def __init__(self, tree, table: str):
        self._tree = tree
        self._table = table

    @property
    def holds(self) -> bool:
        """The known loop's verdict (certificate.json's "holds")."""
        return bool(self._tree["holds"])

    @property
    def gamma(self) -> Optional[float]:
        """The scenario's gamma, or None."""
        return self._tree["gamma"]

    @property
    def region(self) -> dict:
        """The joint box searched (lower, upper) and the search's starts, evaluations and seed."""
        return dict(self._tree["region"])

    @property
    def loops(self) -> dict:
        """{"known": {...}, "unknown": {...}}: each loop's figures, as in certificate.json."""
        return {k: dict(v) for k, v in self._tree["loops"].items()}

    @property
    def table(self) -> str:
        """The table `visforce certify` prints."""
        return self._table

    def to_dict(self) -> dict:
        """certificate.json's tree (a deep copy)."""
        import copy

        return copy.deepcopy(self._tree)

    def __repr__(self) -> str:
        return f"<visforce.SpatialCertificate '{self._tree['scenario']}': holds={self.holds}>"
