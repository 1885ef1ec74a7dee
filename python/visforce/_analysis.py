"""visforce.certify, visforce.margins and visforce.tune: the files `visforce certify|margins|tune`
write, as Python objects.

Each returns a record (visforce/_certificate_results.py, visforce/_analysis_results.py) whose to_dict() equals the command line's JSON
file read with json.load (same keys in the same order, same numbers to the last bit). What the
command line writes beside it is an attribute of the record: margins(...).map (margins_map.csv),
tune(...).tuned (the tuned scenario's YAML) and tune(...).tradeoff (tradeoff.csv).
"""

import math
import numbers
from typing import Any, Callable, Dict, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _visforce
from ._analysis_results import ChainMarginsReport, MarginsReport, SpatialMarginsReport, TuneResult
from ._certificate_results import Certificate, ChainCertificate, SpatialCertificate
from ._scenario_arg import ScenarioLike, SpatialScenario, as_scenario


def _real(value: Any, name: str) -> float:
    """`value` as a float; TypeError naming `name` for anything that is not a real number (bool neither)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name} = {value!r}: must be a real number, not {type(value).__name__}")
    return float(value)


def _choice(value: Any, name: str, choices: Sequence[str]) -> str:
    if not isinstance(value, str):
        raise TypeError(f"{name} = {value!r}: must be a str, one of {', '.join(choices)}")
    if value not in choices:
        raise ValueError(f"{name} = {value!r}: must be one of {', '.join(choices)}")
    return value


def _progress(progress: Optional[Callable[[int, int], Any]]) -> Optional[Callable[[int, int], Any]]:
    if progress is not None and not callable(progress):
        raise TypeError(f"progress = {progress!r}: must be callable or None")
    return progress


def certify(
    scenario: ScenarioLike,
    worst_case: bool = True,
    gamma_w: Optional[float] = None,
    progress: Optional[Callable[[int, int], Any]] = None,
) -> Union[Certificate, ChainCertificate, SpatialCertificate]:
    """Certifies Theorems 1 and 2 for the scenario's known and unknown loops and the estimated loop's
    two-channel inequality, as `visforce certify` does; returns certificate.json as a Certificate,
    or, for a scenario whose arm is a URDF (arm.urdf), as a ChainCertificate (no estimated loop:
    gamma_w is refused), or for a three-dimensional scenario (a SpatialScenario, or a file with a
    task section) as a SpatialCertificate (worst_case and progress do not apply, gamma_w is refused).

    scenario: a Scenario or a scenario file's path. worst_case=False skips the worst-case search
    (`--no-worst-case`). gamma_w: the estimated loop's gamma_w, finite and > 0 (`--gamma-w`); None
    takes 1.01 x the known loop's gamma_min over the region. progress: called as progress(done, total)
    after each probe of the worst-case search (both loops'), one call at a time; an exception it
    raises is raised once certify has finished.

    Its to_dict() equals certificate.json read with json.load. The GIL is released while it computes.
    Raises ValueError for a bad gamma_w or a scenario on the MuJoCo plant (the certificate is the
    analytic model's), ScenarioError for an invalid scenario file.
    """
    if not isinstance(worst_case, bool):
        raise TypeError(f"worst_case = {worst_case!r}: must be True or False")
    if gamma_w is not None:
        gamma_w = _real(gamma_w, "gamma_w")
        if not (math.isfinite(gamma_w) and gamma_w > 0):
            raise ValueError(f"gamma_w = {gamma_w!r}: must be finite and > 0")
    resolved = as_scenario(scenario, spatial=True)
    if SpatialScenario is not None and isinstance(resolved, SpatialScenario):
        if gamma_w is not None:
            raise ValueError("gamma_w: a three-dimensional scenario has no estimated loop to certify")
        tree, table = _visforce._certify_spatial(resolved)
        return SpatialCertificate(tree, table)
    tree = _visforce._certify(resolved, worst_case, gamma_w, _progress(progress))
    # A URDF arm's certificate.json has the chain's fields (its region is sampled, not gridded).
    return ChainCertificate.from_dict(tree) if "not_covered" in tree else Certificate.from_dict(tree)


def margins(
    scenario: ScenarioLike, progress: Optional[Callable[[int, int], Any]] = None
) -> Union[MarginsReport, ChainMarginsReport, SpatialMarginsReport]:
    """Local stability of the sampled loop at its equilibrium, as `visforce margins` reports it: the
    monodromy's spectral radius, the camera and force sensor delay margins, the control rate margin
    and rho over camera rates x latencies (docs/margins.md).

    scenario: a Scenario or a scenario file's path, with a `sensing` section. progress: called as
    progress(done, total) after each cell of the map, one call at a time.

    Returns a MarginsReport, for a three-dimensional scenario (a SpatialScenario, or a file with a
    task section: docs/three-d.md) a SpatialMarginsReport, or for a scenario whose arm is a URDF
    (arm.urdf) a ChainMarginsReport,
    whose to_dict() equals margins.json, with margins_map.csv's columns as `.map`. The GIL is released
    while it computes. Raises ValueError for a scenario without a `sensing` section, on the MuJoCo
    plant, or whose equilibrium or sampling period cannot be formed.
    """
    resolved = as_scenario(scenario, spatial=True)
    tree, rho_map = _visforce._margins(resolved, _progress(progress))
    if SpatialScenario is not None and isinstance(resolved, SpatialScenario):
        return SpatialMarginsReport.from_dict(tree, map=rho_map)
    # A URDF arm's margins.json has the chain's equilibrium and its self-motion.
    record = ChainMarginsReport if "self_motion" in tree else MarginsReport
    return record.from_dict(tree, map=rho_map)


_BOUND_KEYS = ("K_xi", "K_p", "K_Fc")


def _bounds(bounds: Optional[Mapping[str, Tuple[float, float]]], tune_K_Fc: bool) -> Dict[str, Tuple[float, float]]:
    if bounds is None:
        return {}
    if not isinstance(bounds, Mapping):
        raise TypeError(f"bounds must be a dict such as {{'K_p': (0.1, 100)}}, not {type(bounds).__name__}")
    out = {}
    for key, pair in bounds.items():
        if key not in _BOUND_KEYS:
            raise ValueError(f"bounds[{key!r}]: unknown gain; must be one of {', '.join(_BOUND_KEYS)}")
        if key == "K_Fc" and not tune_K_Fc:
            raise ValueError("bounds['K_Fc'] is given but tune_K_Fc is False: K_Fc stays the scenario's")
        name = f"bounds[{key!r}]"
        is_pair = isinstance(pair, (Sequence, np.ndarray)) and not isinstance(pair, (str, bytes))
        if not is_pair:
            raise TypeError(f"{name} = {pair!r}: must be a pair (lo, hi)")
        if len(pair) != 2:
            raise ValueError(f"{name} = {pair!r}: must be a pair (lo, hi), not {len(pair)} values")
        lo, hi = (_real(v, name) for v in pair)
        # The command line's rule (--bounds): a log-scaled search needs 0 < lo <= hi.
        if not (math.isfinite(lo) and math.isfinite(hi) and 0 < lo <= hi):
            raise ValueError(f"{name} = ({lo!r}, {hi!r}): must satisfy 0 < lo <= hi, both finite")
        out[key] = (lo, hi)
    return out


def tune(
    scenario: ScenarioLike,
    loop: str = "unknown",
    bounds: Optional[Mapping[str, Tuple[float, float]]] = None,
    objective: str = "gamma",
    tune_K_Fc: bool = False,
    target_latency: float = 0.1,
    progress: Optional[Callable[[int, int], Any]] = None,
) -> TuneResult:
    """Chooses K_xi and K_p (and K_Fc with tune_K_Fc=True) as `visforce tune` does: minimising the
    certified gamma over analysis.region (objective="gamma"), or maximising the sampled loop's camera
    delay margin with that gamma <= analysis.gamma (objective="delay_margin", needs `sensing`).

    scenario: a Scenario or a scenario file's path. loop: "unknown" (the implementable loop, default) or "known". bounds: {gain: (lo, hi)} for any of
    "K_xi", "K_p", "K_Fc" with 0 < lo <= hi (default (0.1, 100) for K_xi and K_p, (0.001, 10) for
    K_Fc); every element of the gain lies in it. target_latency [s]: delay_margin's first target, in
    (0, analysis.margins.max_latency]. progress: called as progress(done, total) after each evaluation
    of the objective; total is the evaluations planned so far and equals done at the last call.

    Returns a TuneResult, whose to_dict() equals tune.json, with the tuned Scenario as `.tuned` and
    tradeoff.csv's columns as `.tradeoff`. The GIL is released while it searches. Raises ValueError
    naming the argument for a bad option, TypeError for a wrong type.
    """
    loop = _choice(loop, "loop", ("known", "unknown"))
    objective = _choice(objective, "objective", ("gamma", "delay_margin"))
    if not isinstance(tune_K_Fc, bool):
        raise TypeError(f"tune_K_Fc = {tune_K_Fc!r}: must be True or False")
    target_latency = _real(target_latency, "target_latency")
    if not (math.isfinite(target_latency) and target_latency > 0):
        raise ValueError(f"target_latency = {target_latency!r}: must be finite and > 0")
    b = _bounds(bounds, tune_K_Fc)
    tree, tuned, tradeoff = _visforce._tune(
        as_scenario(scenario, what="visforce.tune"),
        loop,
        objective,
        b.get("K_xi"),
        b.get("K_p"),
        b.get("K_Fc"),
        tune_K_Fc,
        target_latency,
        _progress(progress),
    )
    return TuneResult.from_dict(tree, tuned=tuned, tradeoff=tradeoff)
