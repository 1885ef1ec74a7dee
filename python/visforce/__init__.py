"""visforce from Python: passivity-based visual force feedback control (docs/python.md).

The package is the C++ library itself, not a reimplementation: scenarios are read and validated by
the same code as `visforce run`, runs and certificates are the command line's to the last bit, and
the long calls release the GIL. Classes, methods and fields have the C++ API's names::

    import visforce
    sc = visforce.Scenario.load("scenarios/paper_stability.yaml", overrides={"controller.K_p": [5, 2.5]})
    run = visforce.run(sc)
    run.t, run.Fx, run.cy          # numpy views, one per trajectory.csv column
    run.summary["empirical_l2_gain"]

Scenarios: Scenario, ScenarioError. Runs: run, run_many, Run. Analysis: certify (Certificate),
margins (MarginsReport), tune (TuneResult), sweep (SweepTable). Files: export_mjcf, plot. The
viewer's page: view (Viewer). Building blocks for a loop of one's own: TwoLinkArm, Camera, Wall,
PassivityController.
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
from ._analysis import certify, margins, tune  # noqa: F401
from ._analysis_results import (  # noqa: F401
    CameraMargin,
    ChainEquilibrium,
    ChainMarginsReport,
    ContinuousOptimum,
    Equilibrium,
    ForceSensorMargin,
    MarginCost,
    MarginsReport,
    ObserverSteadyState,
    SelfMotion,
    SpatialEquilibrium,
    SpatialMarginsReport,
    TuneBounds,
    TuneGains,
    TuneResult,
)
from ._certificate_results import (  # noqa: F401
    Certificate,
    CertificateLoops,
    ChainCertificate,
    ChainCertificateLoops,
    ChainLoopCertificate,
    ChainRegion,
    EstimatedBound,
    EstimatedLoopCertificate,
    Inequality32,
    LoopCertificate,
    WorstCaseProbe,
)
from ._certificate_results import SpatialCertificate  # noqa: F401
from ._export import FIGURES, export_mjcf, plot  # noqa: F401
from ._scenario_arg import SpatialScenario  # noqa: F401
from ._sweep import SweepTable, sweep  # noqa: F401
from ._view import Viewer, view  # noqa: F401
from . import _renamed

_renamed.install(globals())


def __getattr__(name: str):
    # Only for names the package does not have: an old one is refused with its new name.
    raise _renamed.renamed_attribute("visforce", name, _renamed.MODULE, f"module 'visforce' has no attribute {name!r}")


__all__ = [
    "Scenario",
    "SpatialScenario",
    "SpatialCertificate",
    "ScenarioError",
    "RenderingUnavailable",
    "Run",
    "run",
    "run_many",
    "certify",
    "Certificate",
    "CertificateLoops",
    "LoopCertificate",
    "ChainCertificate",
    "ChainCertificateLoops",
    "ChainLoopCertificate",
    "ChainRegion",
    "Inequality32",
    "WorstCaseProbe",
    "EstimatedLoopCertificate",
    "EstimatedBound",
    "margins",
    "MarginsReport",
    "Equilibrium",
    "ChainMarginsReport",
    "ChainEquilibrium",
    "SelfMotion",
    "SpatialMarginsReport",
    "SpatialEquilibrium",
    "CameraMargin",
    "ForceSensorMargin",
    "ObserverSteadyState",
    "tune",
    "MarginCost",
    "TuneResult",
    "TuneBounds",
    "TuneGains",
    "ContinuousOptimum",
    "sweep",
    "SweepTable",
    "export_mjcf",
    "plot",
    "FIGURES",
    "view",
    "Viewer",
    "TwoLinkArm",
    "Camera",
    "Wall",
    "PassivityController",
    "__version__",
]
# The three-dimensional loop needs the robot layer (VISFORCE_WITH_URDF).
if SpatialScenario is None:
    __all__.remove("SpatialScenario")
