"""visforce.run, visforce.run_many and the Run they return."""

import os
from typing import Any, Callable, Dict, List, Optional, Sequence, Union

import numpy as np

from . import _visforce
from ._scenario_arg import ScenarioLike, as_scenario

# Columns that belong together, as (n, 2) views: name -> the two trajectory.csv columns.
# The vectors with one entry per joint: (samples, n) on a URDF arm of n > 2 joints (arm.urdf).
_JOINT_VECTORS = {"q": "q", "dq": "dq", "xi": "xi", "u_d": "ud", "tau": "tau"}

_PAIRS = {
    "q": ("q1", "q2"),
    "dq": ("dq1", "dq2"),
    "p_wc": ("x", "y"),
    "p_wo": ("xo", "yo"),
    "F": ("Fx", "Fy"),
    "f": ("fx", "fy"),
    "c": ("cx", "cy"),
    "s": ("s1", "s2"),
    "xi": ("xi1", "xi2"),
    "u_d": ("ud1", "ud2"),
    "tau": ("tau1", "tau2"),
    "s_used": ("s1_used", "s2_used"),
    "p_wo_hat": ("xo_hat", "yo_hat"),
    "dp_wo_hat": ("vxo_hat", "vyo_hat"),
}


# A three-dimensional run's vectors: name -> (its first column, its length).
_SPATIAL_VECTORS = {
    "s": ("sF", 6),
    "p_tool": ("xt", 3),
    "p_cam": ("xc", 3),
    "p_o": ("xo", 3),
    "F": ("Fx", 3),
    "d": ("dx", 3),
    "e_R": ("eRx", 3),
    "f": ("fx", 2),
    "c": ("cx", 2),
}


class Run:
    """One finished run of a scenario: its trajectory as numpy arrays, its summary and its events.

    Every column of trajectory.csv is an attribute (run.t, run.q1, run.Fx, run.cy, ...; run.columns
    lists them in order), and pairs are (n, 2) arrays (run.q, run.dq, run.F, run.f, run.c, run.s,
    run.xi, run.u_d, run.tau, run.p_wc, run.p_wo, and run.s_used / run.p_wo_hat / run.dp_wo_hat when
    the run has them). All are read-only views of the run's own samples in C++ (strided: one sample
    is one struct), so nothing is copied; np.ascontiguousarray(run.Fx) gives a packed copy, and
    run.data all columns as one (columns x samples) copy.

    run.summary is summary.json's content as a dict, run.events a list of {t, kind, detail},
    run.status "ok", "assumption_violated" or "failed", and run.write(folder) writes the files of
    `visforce run` (trajectory.csv, summary.json; camera.csv and the video with a rendered camera).
    """

    def __init__(self, result: "_visforce._RunResult"):
        self._result = result
        self._index = {name: i for i, name in enumerate(result.columns)}
        self._views = [result.column(i) for i in range(len(self._index))]
        self._pairs: Dict[str, np.ndarray] = {}

    @property
    def data(self) -> np.ndarray:
        """Every column in one new C-contiguous float64 array of shape (len(columns), samples): a copy."""
        return np.stack(self._views) if self._views else np.empty((0, 0))

    @property
    def columns(self) -> List[str]:
        """trajectory.csv's columns, in order."""
        return list(self._result.columns)

    @property
    def scenario(self) -> "_visforce.Scenario":
        """The scenario that ran."""
        return self._result.scenario

    @property
    def summary(self) -> Dict[str, Any]:
        """summary.json's content (a new dict each time)."""
        return self._result.summary

    @property
    def events(self) -> List[Dict[str, Any]]:
        """The run's events in time order, each {"t": s, "kind": ..., "detail": ...} (summary.json's "events")."""
        return self._result.events

    @property
    def status(self) -> str:
        """"ok", "assumption_violated" (finished, with events of the analysis' assumptions) or "failed"."""
        return self._result.status

    def __getattr__(self, name: str) -> np.ndarray:
        index = self.__dict__.get("_index", {})
        if name in index:
            return self._views[index[name]]
        spatial = _SPATIAL_VECTORS.get(name)
        if spatial and "sF" in index:
            if name not in self._pairs:
                first, size = spatial
                stacked = np.stack([self._views[index[first] + i] for i in range(size)], axis=1)
                stacked.flags.writeable = False
                self._pairs[name] = stacked
            return self._pairs[name]
        prefix = _JOINT_VECTORS.get(name)
        if prefix and f"{prefix}3" in index:
            # A URDF arm of n > 2 joints: its joint vectors are (samples, n), a read-only copy.
            if name not in self._pairs:
                joints = [self._views[index[f"{prefix}{i}"]] for i in range(1, len(index)) if f"{prefix}{i}" in index]
                stacked = np.stack(joints, axis=1)
                stacked.flags.writeable = False
                self._pairs[name] = stacked
            return self._pairs[name]
        pair = _PAIRS.get(name)
        if pair and pair[0] in index and "sF" not in index:
            if name not in self._pairs:
                self._pairs[name] = self._result.pair(index[pair[0]])
            return self._pairs[name]
        raise AttributeError(f"Run has no column or attribute {name!r} (columns: {', '.join(index)})")

    def __dir__(self):
        pairs = [p for p, (a, _) in _PAIRS.items() if a in self._index]
        return sorted(set(super().__dir__()) | set(self._index) | set(pairs))

    def __len__(self) -> int:
        return len(self._views[0]) if self._views else 0

    def as_dict(self) -> Dict[str, np.ndarray]:
        """{column: array} in trajectory.csv's order (views, no copies)."""
        return {name: self._views[i] for name, i in self._index.items()}

    def write(self, folder: Union[str, "os.PathLike[str]"], save_frames: bool = False) -> None:
        """Writes the files `visforce run --out folder` writes, byte for byte (the folder is made when missing)."""
        self._result.write(os.fspath(folder), save_frames)

    def __repr__(self) -> str:
        return f"<visforce.Run '{self.scenario.name}': {self.status}, {len(self)} samples>"


def run(scenario: ScenarioLike) -> Run:
    """Runs `scenario` (a Scenario, or a scenario file's path) on the plant it names, as `visforce run` does.

    The GIL is released while it runs, so Python threads can run scenarios in parallel. Raises
    ScenarioError for an invalid file, ValueError when the scenario cannot be built on its plant, and
    RenderingUnavailable when a rendered camera finds no GL context. A three-dimensional scenario (a
    SpatialScenario, or a file with a task section) runs its loop on the analytic plant; its vectors
    are run.s (6 columns: sF, scx, scy, eRx, eRy, eRz), run.p_tool, run.p_cam, run.p_o, run.F, run.d,
    run.e_R (3 each), run.f and run.c (2 each), and the joint vectors (samples, n). A run whose assumptions break
    or whose integration fails still returns, with run.status and run.events saying so.
    """
    resolved = as_scenario(scenario, spatial=True)
    if isinstance(resolved, _visforce.Scenario):
        return Run(_visforce._run(resolved))
    return Run(_visforce._run_spatial(resolved))


def run_many(
    scenarios: Sequence[ScenarioLike],
    threads: Optional[int] = None,
    progress: Optional[Callable[[int, int], Any]] = None,
) -> List[Run]:
    """Runs every scenario, in parallel in C++ on `threads` threads (None: every core), and returns
    the runs in input order; each is what run() returns, whatever the thread count. When a run raises,
    the first such error in input order is raised after all have finished. progress: called as
    progress(done, total) after each finished run, one call at a time; an exception it raises is
    raised once every run has finished."""
    if threads is not None and (not isinstance(threads, int) or threads < 1):
        raise ValueError(f"threads = {threads!r}: must be an int >= 1, or None for every core")
    if progress is not None and not callable(progress):
        raise TypeError(f"progress = {progress!r}: must be callable or None")
    resolved = [as_scenario(s, what="visforce.run_many") for s in scenarios]
    return [Run(r) for r in _visforce._run_many(resolved, threads or 0, progress)]
