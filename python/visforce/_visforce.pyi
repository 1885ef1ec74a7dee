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
    def load(path: Union[str, os.PathLike[str]], overrides: Overrides = None) -> Scenario:
        """The scenario file at `path`, with `overrides` ({key: value} or "KEY=VALUE" strings, as
        `--set`) applied before validation. ScenarioError names every bad key and value."""
    @staticmethod
    def from_yaml(text: str, overrides: Overrides = None) -> Scenario:
        """A scenario from YAML text, with optional overrides as for load()."""
    def to_yaml(self) -> str:
        """The resolved scenario as YAML that from_yaml() reads back to the same scenario."""
    def to_dict(self) -> Dict[str, Any]:
        """The resolved scenario as a dict, in the order of the file format."""
    def with_overrides(self, overrides: Overrides) -> Scenario:
        """A new scenario: this one with `overrides` applied and validated again."""
    def __getitem__(self, key: str) -> Any:
        """The resolved value at a key path, e.g. sc["wall.stiffness"] or sc["arm.masses[1]"]."""
    def __contains__(self, key: str) -> bool: ...
    @property
    def name(self) -> str:
        """The scenario's name (the default output folder's)."""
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

# --- three dimensions (docs/three-d.md) ---------------------------------------------------------

def _names_spatial_task(path: Union[str, os.PathLike[str]]) -> bool: ...

class _Viewer:
    def __init__(self, scenario: Scenario, host: str, port: int, out: str, max_duration: float) -> None: ...
    @property
    def url(self) -> str: ...
    @property
    def running(self) -> bool: ...
    def stop(self) -> None: ...

class SpatialScenario:
    """A validated three-dimensional scenario (a file with `task: {space: spatial, ...}`); immutable."""

    @staticmethod
    def load(path: Union[str, os.PathLike[str]], overrides: Optional[Any] = None) -> "SpatialScenario": ...
    @property
    def name(self) -> str: ...
    @property
    def dof(self) -> int: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def to_yaml(self) -> str: ...

class _SpatialRunResult:
    scenario: SpatialScenario
    columns: List[str]
    def column(self, i: int) -> npt.NDArray[np.float64]: ...
    @property
    def status(self) -> str: ...
    @property
    def summary(self) -> Dict[str, Any]: ...
    @property
    def events(self) -> List[Dict[str, Any]]: ...
    @property
    def steps(self) -> int: ...
    def write(self, folder: Union[str, os.PathLike[str]], save_frames: bool = False) -> None: ...

def _run_spatial(scenario: SpatialScenario) -> _SpatialRunResult: ...
def _certify_spatial(scenario: SpatialScenario) -> Tuple[Dict[str, Any], str]: ...

# --- building blocks ----------------------------------------------------------------------------

# A 2-vector argument: a numpy array of shape (2,) of a real dtype (float64 is read in place, integer
# and other float dtypes converted) or a list/tuple of 2 numbers. Another dtype raises TypeError,
# another shape or a non-finite value ValueError.
Vector2 = Union[npt.NDArray[Any], Sequence[float]]
ScenarioArg = Union[Scenario, str, os.PathLike[str]]

class TwoLinkArm:
    """The two-link planar arm: dynamics (1), (3) and its Jacobian (5), with the C++ TwoLinkArm's
    method names. q [rad] and dq [rad/s] are Vector2; results are new float64 arrays. Immutable."""

    def __init__(
        self,
        *,
        lengths: Vector2 = (0.3, 0.3),
        masses: Vector2 = (1.0, 1.0),
        com: Vector2 = (0.15, 0.15),
        inertia: Vector2 = (0.0075, 0.0075),
        gravity: float = 0.0,
    ) -> None:
        """Link lengths l_i [m], masses m_i [kg], centre-of-mass distances lc_i from joint i [m],
        inertias I_i about the centre of mass [kg m²], gravity along −Y_w [m/s²]."""
    @staticmethod
    def from_scenario(scenario: ScenarioArg) -> TwoLinkArm:
        """The plant's arm of `scenario` (a Scenario or a scenario file's path)."""
    @property
    def parameters(self) -> Dict[str, Any]:
        """{'lengths', 'masses', 'com', 'inertia', 'gravity'}, as the scenario's arm.* keys."""
    def mass_matrix(self, q: Vector2) -> npt.NDArray[np.float64]:
        """Inertia matrix M(q) of (1) [kg m²], shape (2, 2)."""
    def coriolis(self, q: Vector2, dq: Vector2) -> npt.NDArray[np.float64]:
        """Coriolis matrix C(q, q̇) of (1), Christoffel form [kg m²/s], shape (2, 2)."""
    def gravity(self, q: Vector2) -> npt.NDArray[np.float64]:
        """Gravity vector g(q) of (1) [N m], shape (2,)."""
    def jacobian(self, q: Vector2) -> npt.NDArray[np.float64]:
        """Manipulator Jacobian J_p(q) of (5) [m/rad], shape (2, 2)."""
    def jacobian_derivative(self, q: Vector2, dq: Vector2) -> npt.NDArray[np.float64]:
        """J̇_p(q, q̇) [m/(rad s)], shape (2, 2)."""
    def end_effector(self, q: Vector2) -> npt.NDArray[np.float64]:
        """End-effector position p_wc(q) in Σ_w [m], shape (2,)."""
    def jacobian_determinant(self, q: Vector2) -> float:
        """det J_p(q) = l1 l2 sin q2 [m²]."""
    def kinetic_energy(self, q: Vector2, dq: Vector2) -> float:
        """½ q̇ᵀ M(q) q̇ [J]."""
    def potential_energy(self, q: Vector2) -> float:
        """The gravity potential [J], zero with each centre of mass at y = 0."""
    def forward_dynamics(self, q: Vector2, dq: Vector2, tau_total: Vector2) -> npt.NDArray[np.float64]:
        """q̈ = M⁻¹(τ_total − C q̇ − g) of (3) [rad/s²]; tau_total [N m] is every generalised force."""

class Camera:
    """The eye-in-hand pinhole camera: image (4), image rate (6), virtual image (7), pixels. Immutable."""

    def __init__(self, *, focal_length: float = 1000.0, depth: float = 0.5, image_size: Optional[Vector2] = None) -> None:
        """Focal length λ [px], depth z_wo of the target's plane [m], image size (W, H) [px] or None."""
    @staticmethod
    def from_scenario(scenario: ScenarioArg) -> Camera:
        """The plant's camera of `scenario` (a Scenario or a scenario file's path)."""
    @property
    def parameters(self) -> Dict[str, Any]:
        """{'focal_length', 'depth', 'image_size'}, as the scenario's camera.* keys."""
    @property
    def scale(self) -> float:
        """λ / z_wo [px/m]."""
    def image(self, theta: float, p_wc: Vector2, p_wo: Vector2) -> npt.NDArray[np.float64]:
        """Image f (4) [px] of the target at p_wo [m], the camera at p_wc [m] rotated by theta [rad]."""
    def image_rate(
        self, theta: float, dtheta: float, f: Vector2, dp_wc: Vector2, dp_wo: Vector2
    ) -> npt.NDArray[np.float64]:
        """Image rate ḟ (6) [px/s]: theta [rad], dtheta [rad/s], f [px], dp_wc and dp_wo [m/s]."""
    @staticmethod
    def virtual_image(theta: float, f: Vector2) -> npt.NDArray[np.float64]:
        """Virtual image c = R(θ) f (7) [px]."""
    def in_image(self, f: Vector2) -> bool:
        """Whether the image point f [px] lies inside the image."""
    def pixel(self, f: Vector2) -> npt.NDArray[np.float64]:
        """The pixel (u, v) of image point f [px]; ValueError without an image_size."""
    def image_of_pixel(self, uv: Vector2) -> npt.NDArray[np.float64]:
        """The image point f [px] of pixel (u, v); ValueError without an image_size."""

class Wall:
    """The compliant wall: contact force (8). Immutable."""

    def __init__(
        self, *, stiffness: Vector2 = (200.0, 0.0), rest_point: Vector2 = (0.3, 0.0), contact: str = "bilateral"
    ) -> None:
        """Stiffness K_e = diag(k_ex, k_ey) [N/m], rest point p_wc0 [m], contact "bilateral" | "unilateral"."""
    @staticmethod
    def from_scenario(scenario: ScenarioArg) -> Wall:
        """The plant's wall of `scenario` (a Scenario or a scenario file's path)."""
    @property
    def parameters(self) -> Dict[str, Any]:
        """{'stiffness', 'rest_point', 'contact'}, as the scenario's wall.* keys."""
    def force(self, p_wc: Vector2) -> npt.NDArray[np.float64]:
        """Contact force (8) on the end-effector at p_wc [m]: K_e (p_wc0 − p_wc) [N]."""
    def penetration(self, p_wc: Vector2) -> float:
        """x0 − x [m]."""
    def in_contact(self, p_wc: Vector2) -> bool:
        """Whether the wall touches the end-effector at p_wc [m]."""

class PassivityController:
    """The control law (19) with the inputs (26): τ = update(q, dq, force=F, image=f, t=t)."""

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
    ) -> None:
        """The scenario's controller, each keyword given overriding it: K_xi, K_p, K_Fc (diagonals),
        desired_force F_dx [N], desired_image c_dy [px], target_velocity "known" | "unknown"."""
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
    ) -> None:
        """A controller from explicit models and gains: k_ex [N/m], desired_force [N], desired_image [px]."""
    def update(
        self, q: Vector2, dq: Vector2, force: Vector2, image: Vector2, t: float, dp_wo: Optional[Vector2] = None
    ) -> npt.NDArray[np.float64]:
        """τ of (19) [N m] from q [rad], dq [rad/s], the contact force [N], the target's image (4) [px],
        t [s], and optionally the target's velocity dp_wo [m/s]."""
    def output(
        self, q: Vector2, dq: Vector2, force: Vector2, image: Vector2, t: float, dp_wo: Optional[Vector2] = None
    ) -> Dict[str, npt.NDArray[np.float64]]:
        """update()'s every intermediate: tau, s, ds, xi, u_xi, u_d, du_d (ControllerOutput's fields)."""
    @property
    def arm(self) -> TwoLinkArm:
        """The controller's own model of the arm."""
    @property
    def camera_scale(self) -> float:
        """λ / z_wo [px/m] of the controller's camera model."""
    @property
    def target_velocity(self) -> str:
        """"known" or "unknown"."""
    @property
    def parameters(self) -> Dict[str, Any]:
        """{'k_ex', 'camera_scale', 'desired_force', 'desired_image', 'K_xi', 'K_p', 'K_Fc', 'target_velocity'}."""
    def _time_update(
        self, q: Vector2, dq: Vector2, force: Vector2, image: Vector2, t: float, n: int
    ) -> float: ...

def _refuse_keywords(cls: type, method: str, renamed: Dict[str, str]) -> None: ...
def _noop(q: Any, dq: Any, force: Any, image: Any, t: Any) -> None: ...

# --- analysis -----------------------------------------------------------------------------------

def _certify(
    scenario: Scenario,
    worst_case: bool = True,
    gamma_w: Optional[float] = None,
    progress: Optional[Callable[[int, int], Any]] = None,
) -> Dict[str, Any]: ...
def _margins(
    scenario: Union[Scenario, SpatialScenario], progress: Optional[Callable[[int, int], Any]] = None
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

# --- files ---------------------------------------------------------------------------------------

def _export_mjcf(scenario: Union[Scenario, SpatialScenario], path: Optional[Union[str, os.PathLike[str]]] = None) -> str: ...
def _plot(
    folders: Sequence[Union[str, os.PathLike[str]]],
    out: Union[str, os.PathLike[str]],
    formats: Sequence[str],
    figures: Sequence[str],
) -> List[str]: ...
def _figure_names() -> List[str]: ...

# --- sweeps -------------------------------------------------------------------------------------

def _sweep(
    file: Union[str, os.PathLike[str]],
    out: Union[str, os.PathLike[str]],
    threads: int = 0,
    shard: Optional[str] = None,
    progress: Optional[Any] = None,
) -> Tuple[Dict[str, npt.NDArray[Any]], int, int, float]: ...
