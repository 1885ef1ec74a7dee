"""Type stubs of visforce._visforce, the compiled half of the package visforce."""

import os
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple, Union, overload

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
    def column(self, i: int) -> npt.NDArray[np.float64]: ...
    def pair(self, i: int) -> npt.NDArray[np.float64]: ...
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
def _run_many(
    scenarios: Sequence[Scenario], threads: int = 0, progress: Optional[Callable[[int, int], Any]] = None
) -> List[_RunResult]: ...

# --- building blocks ----------------------------------------------------------------------------

# A 2-vector argument: a numpy array of shape (2,) of a real dtype (float64 is read in place, integer
# and other float dtypes converted) or a list/tuple of 2 numbers. Another dtype raises TypeError,
# another shape or a non-finite value ValueError.
Vector2 = Union[npt.NDArray[Any], Sequence[float]]
ScenarioArg = Union[Scenario, str, os.PathLike[str]]

class TwoLinkArm:
    """The two-link planar arm: dynamics (1), (3) and its Jacobian (5). Results are new float64 arrays."""

    def __init__(
        self,
        *,
        lengths: Vector2 = (0.3, 0.3),
        masses: Vector2 = (1.0, 1.0),
        com: Vector2 = (0.15, 0.15),
        inertia: Vector2 = (0.0075, 0.0075),
        gravity: float = 0.0,
    ) -> None: ...
    @staticmethod
    def from_scenario(scenario: ScenarioArg) -> TwoLinkArm: ...
    @property
    def parameters(self) -> Dict[str, Any]: ...
    def M(self, q: Vector2) -> npt.NDArray[np.float64]: ...
    def C(self, q: Vector2, dq: Vector2) -> npt.NDArray[np.float64]: ...
    def g(self, q: Vector2) -> npt.NDArray[np.float64]: ...
    def J_p(self, q: Vector2) -> npt.NDArray[np.float64]: ...
    def dJ_p(self, q: Vector2, dq: Vector2) -> npt.NDArray[np.float64]: ...
    def end_effector(self, q: Vector2) -> npt.NDArray[np.float64]: ...
    def jacobian_determinant(self, q: Vector2) -> float: ...
    def kinetic_energy(self, q: Vector2, dq: Vector2) -> float: ...
    def potential_energy(self, q: Vector2) -> float: ...
    def forward_dynamics(self, q: Vector2, dq: Vector2, tau_total: Vector2) -> npt.NDArray[np.float64]: ...

class Camera:
    """The eye-in-hand pinhole camera: image (4), image rate (6), virtual image (7), pixels."""

    def __init__(self, *, focal_length: float = 1000.0, depth: float = 0.5, image_size: Optional[Vector2] = None) -> None: ...
    @staticmethod
    def from_scenario(scenario: ScenarioArg) -> Camera: ...
    @property
    def parameters(self) -> Dict[str, Any]: ...
    @property
    def scale(self) -> float: ...
    def image(self, theta: float, p_wc: Vector2, p_wo: Vector2) -> npt.NDArray[np.float64]: ...
    def image_rate(
        self, theta: float, dtheta: float, f: Vector2, dp_wc: Vector2, dp_wo: Vector2
    ) -> npt.NDArray[np.float64]: ...
    @staticmethod
    def virtual_image(theta: float, f: Vector2) -> npt.NDArray[np.float64]: ...
    def in_image(self, f: Vector2) -> bool: ...
    def pixel(self, f: Vector2) -> npt.NDArray[np.float64]: ...
    def image_of_pixel(self, uv: Vector2) -> npt.NDArray[np.float64]: ...

class Wall:
    """The compliant wall: contact force (8)."""

    def __init__(
        self, *, stiffness: Vector2 = (200.0, 0.0), rest_point: Vector2 = (0.3, 0.0), contact: str = "bilateral"
    ) -> None: ...
    @staticmethod
    def from_scenario(scenario: ScenarioArg) -> Wall: ...
    @property
    def parameters(self) -> Dict[str, Any]: ...
    def force(self, p_wc: Vector2) -> npt.NDArray[np.float64]: ...
    def penetration(self, p_wc: Vector2) -> float: ...
    def in_contact(self, p_wc: Vector2) -> bool: ...

class PassivityController:
    """The control law (19) with the inputs (26): τ = update(q, dq, F, f, t)."""

    @overload
    def __init__(
        self,
        scenario: ScenarioArg,
        *,
        K_xi: Optional[Vector2] = None,
        K_p: Optional[Vector2] = None,
        K_Fc: Optional[Vector2] = None,
        desired_force: Optional[float] = None,
        desired_image: Optional[float] = None,
        target_velocity: Optional[str] = None,
    ) -> None: ...
    @overload
    def __init__(
        self,
        *,
        arm: TwoLinkArm = ...,
        camera: Camera = ...,
        k_ex: float = 200.0,
        desired_force: float = 18.0,
        desired_image: float = 0.0,
        K_xi: Vector2 = (0.1, 0.1),
        K_p: Vector2 = (1.0, 0.1),
        K_Fc: Vector2 = (10.0, 0.1),
    ) -> None: ...
    def update(
        self, q: Vector2, dq: Vector2, F: Vector2, f: Vector2, t: float, dp_wo: Optional[Vector2] = None
    ) -> npt.NDArray[np.float64]: ...
    def output(
        self, q: Vector2, dq: Vector2, F: Vector2, f: Vector2, t: float, dp_wo: Optional[Vector2] = None
    ) -> Dict[str, npt.NDArray[np.float64]]: ...
    @property
    def arm(self) -> TwoLinkArm: ...
    @property
    def camera_scale(self) -> float: ...
    @property
    def target_velocity(self) -> str: ...
    @property
    def parameters(self) -> Dict[str, Any]: ...
    def _time_update(self, q: Vector2, dq: Vector2, F: Vector2, f: Vector2, t: float, n: int) -> float: ...

def _noop(q: Any, dq: Any, F: Any, f: Any, t: Any) -> None: ...

# --- analysis -----------------------------------------------------------------------------------

def _certify(
    scenario: Scenario,
    worst_case: bool = True,
    gamma_w: Optional[float] = None,
    progress: Optional[Callable[[int, int], Any]] = None,
) -> Dict[str, Any]: ...
def _margins(
    scenario: Scenario, progress: Optional[Callable[[int, int], Any]] = None
) -> Tuple[Dict[str, Any], Dict[str, npt.NDArray[np.float64]]]: ...
def _tune(
    scenario: Scenario,
    loop: str,
    objective: str,
    K_xi_bounds: Optional[Tuple[float, float]],
    K_p_bounds: Optional[Tuple[float, float]],
    K_Fc_bounds: Optional[Tuple[float, float]],
    tune_K_Fc: bool,
    target_latency: float,
    progress: Optional[Callable[[int, int], Any]] = None,
) -> Tuple[Dict[str, Any], Scenario, Optional[Dict[str, npt.NDArray[Any]]]]: ...

# --- sweeps -------------------------------------------------------------------------------------

def _sweep(
    file: Union[str, os.PathLike[str]],
    out: Union[str, os.PathLike[str]],
    threads: int = 0,
    shard: Optional[str] = None,
    progress: Optional[Any] = None,
) -> Tuple[Dict[str, npt.NDArray[Any]], int, int, float]: ...
