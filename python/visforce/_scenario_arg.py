"""The scenario argument every call takes: a Scenario, or the path of a scenario file."""

import os
from typing import Union

from ._visforce import Scenario

ScenarioLike = Union[Scenario, str, "os.PathLike[str]"]


def as_scenario(scenario: ScenarioLike) -> Scenario:
    """`scenario` itself, or the scenario file it names loaded (ScenarioError when invalid)."""
    if isinstance(scenario, Scenario):
        return scenario
    if isinstance(scenario, (str, os.PathLike)):
        return Scenario.load(scenario)
    raise TypeError(f"expected a visforce.Scenario or a scenario file's path, not {type(scenario).__name__}")
