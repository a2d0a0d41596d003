"""Type stubs of the extension module ``symdyn._symdyn`` (re-exported by ``symdyn``)."""

from os import PathLike
from typing import Any, Dict, List, Tuple, Union

import numpy as np
import numpy.typing as npt

ArrayLike = npt.ArrayLike
"""One state ``(n,)`` or a batch ``(k, n)`` of joint values; integers and lists are converted."""
Array = npt.NDArray[np.float64]

class SymdynError(ValueError):
    """Every error symdyn raises."""

class ShapeError(SymdynError):
    """An argument of the wrong shape, or arguments with different numbers of states."""

class DTypeError(SymdynError):
    """An argument whose elements are not real numbers."""

class NonFiniteError(SymdynError):
    """A NaN or infinite input, or a result that overflowed (never returned)."""

class UnknownRobotError(SymdynError):
    """Neither a compiled-in robot nor a robot file."""

class RobotFileError(SymdynError):
    """A robot file or URDF that cannot be read or is invalid."""

class NotAvailableError(SymdynError):
    """A function the robot does not have (singular M; the numeric reference's regressor)."""

class SimulationError(SymdynError):
    """Invalid ``simulate`` settings (the messages of ``symdyn simulate``)."""

class TimingError(SymdynError):
    """A ``Controller.step`` at a time other than its sample time (early, late, or not
    advancing), beyond the controller's tolerance."""

def robots() -> List[str]:
    """The compiled-in robots' names."""

def load(path: Union[str, PathLike[str]]) -> Robot:
    """A robot file (DH or URDF pointer), its symbolic expansion compiled at run time (the JIT;
    interpreted where the JIT does not run)."""

def instruction_set() -> str:
    """The instruction set of the batched entry points: ``sse2``, ``avx2`` or ``avx512``."""

def simulate(**flags: Any) -> Dict[str, Any]:
    """One run of the delay controller with ``symdyn simulate``'s flags as keywords
    (``delay=1.0, robot="baxter_left", trajectory=None, no_predictor=False, alpha=[...], ...``).
    The default is the paper's setting (torque commands, every feedback path through the
    delay, gravity compensated by the robot). Plant and mode keywords:
    ``robot_side_loop="off" | "mhat:20" | "diagonal:20" | "diagonal:KP,KD"`` (``servo`` is the
    old name), ``open_loop=True`` (commands from the model alone), ``plant_friction=[viscous,
    coulomb]``, ``payload=kg, payload_at=t``, ``push=[joint, nm, t0, t1]``,
    ``encoder_resolution=rad``, ``plant_sea=True | "baxter" | [k, b, k_tau]`` (series elastic
    actuators, the friction in the gearboxes), ``torque_sensor_resolution=nm,
    torque_sensor_noise=sigma`` (the reported effort); the link to the robot: ``network_delay=s, delay_jitter=s,
    packet_loss=p`` (commands buffered and applied at exactly t + D; a lost one holds the last),
    ``measurement_delay=s`` (the controller reads the state of t − S and compensates D + S),
    ``command_rate_limit=nm_per_s``; integral action on the measured error (torque mode, an
    extension beyond the paper): ``integral="auto"`` (a third of its margin through the delay)
    or ``integral=k_i``; the incremental predictor (torque mode with a fixed model, an
    extension): ``scheme="incremental", incremental_tolerance=rad, incremental_refresh=steps,
    incremental_audit=True`` (``summary["incremental"]`` reports what it did).
    Returns ``summary``, ``report``, ``joint_names`` and arrays ``t`` (s,), ``q``, ``qd``,
    ``q_des``, ``qd_des``, ``e1``, ``tau_cmd``, ``tau``, ``q_pred``, ``effort`` (s, n)."""

class Controller:
    """The paper's delay controller (a predictor and the feedback-linearizing tracking law),
    stepped by your own loop against your own plant.

    ``Controller(robot="baxter_left", delay=1.0, **settings)``: ``robot`` is a compiled-in name,
    a robot file (JIT) or a ``Robot``. Settings are ``simulate``'s controller keywords
    (``trajectory``, ``no_predictor``, ``scheme``, ``no_midpoint``, ``incremental_tolerance``,
    ``incremental_refresh``, ``alpha``, ``beta``, ``initial``, ``disturbance_estimate``, ``disturbance_filter``, ``robot_side_loop``,
    ``measurement_delay``: the controller then compensates D + S) with its
    defaults (Baxter: the paper's task, torque mode, gravity compensated by the robot), and
    ``tolerance`` (s; default ``ts / 10``). Plant keywords raise ``SimulationError``."""

    def __init__(
        self,
        robot: Union[str, PathLike[str], "Robot", None] = None,
        delay: float = 1.0,
        **settings: Any,
    ) -> None: ...
    def step(self, t: float, q: ArrayLike, qd: ArrayLike, effort: ArrayLike | None = None) -> Array:
        """One control step at ``t = steps * ts`` with the measured ``q``, ``qd`` (``(n,)``):
        the torque to send now, applied by the robot at ``t + D``. Raises ``ShapeError``,
        ``NonFiniteError``, ``TimingError``."""
    def reset(self) -> None:
        """Starts over: the initial input history, the next step at t = 0."""
    @property
    def prediction(self) -> Tuple[Array, Array]:
        """``(q, qd)`` the last step predicted for ``t + D``."""
    @property
    def setpoint(self) -> Tuple[Array, Array, Array, Array] | None:
        """With a robot-side loop: the last command's ``(q_start, qd_start, q_end, qd_end)``."""
    @property
    def initial_torque(self) -> Array:
        """The torque the robot applies over ``[0, D)``."""
    @property
    def ts(self) -> float: ...
    @property
    def delay(self) -> float: ...
    @property
    def dof(self) -> int: ...
    @property
    def robot(self) -> str: ...
    @property
    def joint_names(self) -> List[str]: ...
    @property
    def robot_compensates_gravity(self) -> bool:
        """Whether the robot adds its own gravity compensation to the commands."""
    @property
    def steps(self) -> int: ...
    @property
    def tolerance(self) -> float: ...
    def time_rust_steps(self, q: ArrayLike, qd: ArrayLike, count: int) -> float:
        """Benchmark aid: ns per step of ``count`` steps taken in Rust alone from a reset (the
        controller is reset afterwards)."""

class Robot:
    """A robot arm: compiled-in (``Robot(name)``), JIT-compiled (``load``) or numeric."""

    def __init__(self, name: str) -> None:
        """A compiled-in robot, or a robot file path (compiled code if it is the very model
        compiled in, else JIT-compiled)."""
    def numeric(self) -> Robot:
        """The numeric reference (RNEA, CRBA, central differences) on the same model."""
    @property
    def name(self) -> str: ...
    @property
    def dof(self) -> int: ...
    @property
    def kind(self) -> str:
        """``"compiled"``, ``"jit"``, ``"interpreted"`` or ``"numeric"``."""
    @property
    def source(self) -> str: ...
    @property
    def has_forward_dynamics(self) -> bool: ...
    @property
    def joint_names(self) -> List[str]: ...
    @property
    def limits(self) -> Dict[str, Array]:
        """``lower``, ``upper``, ``velocity``, ``effort`` arrays (n,), ±inf where not given."""
    @property
    def gravity_vector(self) -> Array:
        """(3,), m/s², base frame."""
    @property
    def parameters(self) -> Array:
        """π, 10n standard inertial parameters."""
    @property
    def base_parameters(self) -> Array:
        """π_b = K π (b,)."""
    @property
    def base_parameter_names(self) -> List[str]: ...
    def mass_matrix(self, q: ArrayLike) -> Array:
        """M(q): (n, n) or (k, n, n)."""
    def coriolis_matrix(self, q: ArrayLike, qd: ArrayLike) -> Array:
        """C(q, q̇): (n, n) or (k, n, n)."""
    def gravity(self, q: ArrayLike) -> Array:
        """G(q): (n,) or (k, n)."""
    def mass_matrix_inverse(self, q: ArrayLike) -> Array:
        """M⁻¹(q): (n, n) or (k, n, n)."""
    def bias(self, q: ArrayLike, qd: ArrayLike) -> Array:
        """C(q, q̇) q̇ + G(q): (n,) or (k, n)."""
    def friction(self, qd: ArrayLike) -> Array:
        """F(q̇): (n,) or (k, n)."""
    def inverse_dynamics(self, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike) -> Array:
        """τ = M q̈ + C q̇ + G: (n,) or (k, n)."""
    def forward_dynamics(self, q: ArrayLike, qd: ArrayLike, tau: ArrayLike) -> Array:
        """q̈ = M⁻¹(τ − C q̇ − G − F): (n,) or (k, n)."""
    def dynamics(self, q: ArrayLike, qd: ArrayLike) -> Tuple[Array, Array, Array, Array]:
        """(M, C, G, M⁻¹) in one call."""
    def tool_pose(self, q: ArrayLike) -> Array:
        """(4, 4) or (k, 4, 4)."""
    def tool_jacobian(self, q: ArrayLike) -> Array:
        """(6, n) or (k, 6, n)."""
    def tool_pose_jacobian(self, q: ArrayLike) -> Tuple[Array, Array]:
        """(T_tip, J_tip): the tool pose (4, 4) and the geometric Jacobian (6, n) in one pass."""
    def link_poses(self, q: ArrayLike) -> Array:
        """The pose of each body frame in the base frame, homogeneous (n, 4, 4)."""
    def tool_jacobian_dot_qd(self, q: ArrayLike, qd: ArrayLike) -> Array:
        """J̇ q̇: (6,) or (k, 6)."""
    def inverse_dynamics_derivatives(
        self, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike
    ) -> Tuple[Array, Array]:
        """(∂τ/∂q, ∂τ/∂q̇)."""
    def forward_dynamics_derivatives(
        self, q: ArrayLike, qd: ArrayLike, tau: ArrayLike
    ) -> Tuple[Array, Array, Array]:
        """(∂q̈/∂q, ∂q̈/∂q̇, ∂q̈/∂τ)."""
    def regressor(self, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike) -> Array:
        """Y: (n, 10n) or (k, n, 10n)."""
    def base_regressor(self, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike) -> Array:
        """Y_b: (n, b) or (k, n, b)."""
    def time_rust(self, function: str, *args: ArrayLike, repeat: int = 5) -> float:
        """ns per state of ``function`` on these states, timed in Rust (best of ``repeat``)."""
