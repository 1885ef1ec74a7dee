"""The scenario argument every call takes: a Scenario, or the path of a scenario file; for
visforce.run, visforce.certify, visforce.margins and visforce.export_mjcf also a SpatialScenario
(docs/three-d.md)."""

import os
from typing import Union

from . import _visforce
from ._visforce import Scenario

ScenarioLike = Union[Scenario, str, "os.PathLike[str]"]

# The extension has the three-dimensional loop when the library was built with its robot layer.
SpatialScenario = getattr(_visforce, "SpatialScenario", None)


def as_scenario(scenario: ScenarioLike, spatial: bool = False, what: str = "this call"):
    """`scenario` itself, or the scenario file it names loaded (ScenarioError when invalid). With
    `spatial`, a three-dimensional scenario (a SpatialScenario, or a file with a task section) is
    taken as one; else it is refused with ValueError naming `what`."""
    if isinstance(scenario, Scenario):
        return scenario
    is_spatial = SpatialScenario is not None and isinstance(scenario, SpatialScenario)
    if not is_spatial and isinstance(scenario, (str, os.PathLike)):
        if not _visforce._names_spatial_task(os.fspath(scenario)):
            return Scenario.load(scenario)
        is_spatial = True
    if is_spatial:
        if not spatial:
            raise ValueError(f"{what} does not take a three-dimensional scenario yet (docs/three-d.md): "
                             "visforce.run, visforce.certify, visforce.margins and visforce.export_mjcf do")
        if SpatialScenario is None:
            raise ValueError("a three-dimensional scenario needs visforce built with VISFORCE_WITH_URDF=ON")
        return scenario if isinstance(scenario, SpatialScenario) else SpatialScenario.load(scenario)
    raise TypeError(f"expected a visforce.Scenario or a scenario file's path, not {type(scenario).__name__}")
