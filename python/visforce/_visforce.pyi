"""Type stubs of visforce._visforce, the compiled half of the package visforce."""

import os
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union, overload

import numpy as np
import numpy.typing as npt

__version__: str

Overrides = Union[Mapping[str, Any], Sequence[str], None]

# --- scenarios ----------------------------------------------------------------------------------

class ScenarioError(ValueError):
    """A scenario (or sweep) that breaks the schema's rules; `problems` lists each, naming the key,
    the value and the rule, as `visforce run` prints them."""

    problems: List[str]

class RenderingUnavailable(RuntimeError):
    """camera.source: rendered, and no OpenGL context could be made (the message says what to install)."""

class Scenario:
    """A validated closed-loop experiment (docs/scenario-format.md); immutable."""

    @staticmethod
    def load(path: Union[str, os.PathLike[str]], overrides: Overrides = None) -> Scenario: ...
    @staticmethod
    def from_yaml(text: str, overrides: Overrides = None) -> Scenario: ...
    def to_yaml(self) -> str: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def with_overrides(self, overrides: Overrides) -> Scenario: ...
    def __getitem__(self, key: str) -> Any: ...
    def __contains__(self, key: str) -> bool: ...
    @property
    def name(self) -> str: ...
    def __eq__(self, other: object) -> bool: ...
    def __hash__(self) -> int: ...

# --- runs ---------------------------------------------------------------------------------------

class _RunResult:
    scenario: Scenario
    columns: List[str]
    data: npt.NDArray[np.float64]
    @property
    def status(self) -> str: ...
    @property
    def summary(self) -> Dict[str, Any]: ...
    @property
    def events(self) -> List[Dict[str, Any]]: ...
    @property
    def steps(self) -> int: ...
    def write(self, folder: Union[str, os.PathLike[str]], save_frames: bool = False) -> None: ...

def _run(scenario: Scenario) -> _RunResult: ...
def _run_many(scenarios: Sequence[Scenario], threads: int = 0) -> List[_RunResult]: ...

# --- analysis -----------------------------------------------------------------------------------

def _certify(scenario: Scenario, worst_case: bool = True, gamma_w: Optional[float] = None) -> Dict[str, Any]: ...
def _margins(scenario: Scenario) -> Tuple[Dict[str, Any], Dict[str, npt.NDArray[np.float64]]]: ...
def _tune(
    scenario: Scenario,
    loop: str,
    objective: str,
    K_xi_bounds: Optional[Tuple[float, float]],
    K_p_bounds: Optional[Tuple[float, float]],
    K_Fc_bounds: Optional[Tuple[float, float]],
    tune_K_Fc: bool,
    target_latency: float,
) -> Tuple[Dict[str, Any], Scenario, Optional[Dict[str, npt.NDArray[Any]]]]: ...

# --- sweeps -------------------------------------------------------------------------------------

def _sweep(
    file: Union[str, os.PathLike[str]],
    out: Union[str, os.PathLike[str]],
    threads: int = 0,
    shard: Optional[str] = None,
    progress: Optional[Any] = None,
) -> Tuple[Dict[str, npt.NDArray[Any]], int, int, float]: ...
