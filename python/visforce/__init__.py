"""visforce from Python: passivity-based visual force feedback control (docs/python.md).

The package is the C++ library itself, not a reimplementation: scenarios are read and validated by
the same code as `visforce run`, runs and certificates are the command line's to the last bit, and
the long calls release the GIL.

    import visforce
    sc = visforce.Scenario.load("scenarios/paper_stability.yaml", overrides={"controller.K_p": [5, 2.5]})
    run = visforce.run(sc)
    run.t, run.Fx, run.cy          # numpy views, one per trajectory.csv column
    run.summary["empirical_l2_gain"]

Scenarios: Scenario, ScenarioError. Runs: run, run_many, Run. Analysis: certify, margins
(MarginsResult), tune (TuneResult), sweep (SweepTable). Building blocks for a loop of one's own:
TwoLinkArm, Camera, Wall, PassivityController.
"""

from ._visforce import (  # noqa: F401
    Camera,
    PassivityController,
    RenderingUnavailable,
    Scenario,
    ScenarioError,
    TwoLinkArm,
    Wall,
    __version__,
)
from ._run import Run, run, run_many  # noqa: F401
from ._analysis import MarginsResult, TuneResult, certify, margins, tune  # noqa: F401
from ._sweep import SweepTable, sweep  # noqa: F401

__all__ = [
    "Scenario",
    "ScenarioError",
    "RenderingUnavailable",
    "Run",
    "run",
    "run_many",
    "certify",
    "margins",
    "MarginsResult",
    "tune",
    "TuneResult",
    "sweep",
    "SweepTable",
    "TwoLinkArm",
    "Camera",
    "Wall",
    "PassivityController",
    "__version__",
]
