"""Type stubs of the native module (Rust, pyo3). Use the functions of ``quadgait`` itself."""

import os

from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

def gaits() -> List[Dict[str, object]]:
    """The five gaits: dicts with name, id, duty_factor, phase (FR, FL, RR, RL lift-off phases), period (s)."""

def fsm_path(start: str, target: str) -> List[str]:
    """The gaits the FSM passes through from ``start`` to ``target``, both included."""

class Error(Exception):
    """The base of every quadgait error."""

class ConfigError(Error, ValueError):
    """A bad argument or setting; the message names it."""

class FileError(Error, OSError):
    """A file that cannot be read or written."""

class FileNotFound(FileError, FileNotFoundError):
    """A file that does not exist."""

class FileExists(FileError, FileExistsError):
    """An output that would overwrite a file."""

class SimulationError(Error, RuntimeError):
    """A run that could not go on (a diverged simulation, a refused controller)."""

class GaitMap:
    """A velocity-gait map: terrain class ("flat", "slope") × stability weight c × swept speed → gait."""

    @staticmethod
    def load(path: Union[str, "os.PathLike[str]"]) -> "GaitMap":  # noqa: F821
        """Loads a map written by ``quadgait map`` or :meth:`save`. OSError if unreadable, ValueError if invalid."""
    @staticmethod
    def from_json(text: str) -> "GaitMap":
        """A map from JSON text; ValueError if invalid."""
    def to_json(self) -> str:
        """The map as JSON text."""
    def save(self, path: Union[str, "os.PathLike[str]"]) -> None:  # noqa: F821
        """Writes the map as JSON."""
    def lookup(self, terrain: str, c: float, speed: float) -> str:
        """The gait for terrain class, c and speed (nearest swept speed; ties go to the lower)."""
    @property
    def speeds(self) -> List[float]:
        """The swept speeds (m/s)."""
    @property
    def rows(self) -> List[Tuple[str, float, List[str]]]:
        """(terrain, c, gaits per speed) for every row."""
    def __eq__(self, other: object) -> bool: ...

class Sim:
    """The bare simulator: the Go2 (or a quadruped URDF) in Rapier on a terrain."""

    def __init__(self, urdf: Optional[str] = None, terrain: str = "flat", dt: float = 0.001, mu: float = 0.8, substeps: Optional[int] = None, pgs_iterations: Optional[int] = None, actuators: str = "go2", sensor_seed: int = 0, foot_forces: bool = False) -> None: ...
    def read_sensors(self) -> Dict[str, Any]:
        """The Go2's simulated sensors now: time, imu_orientation (qx, qy, qz, qw), gyroscope, accelerometer (3),
        q, qd (12), foot_force (4 or None). Once per step."""
    def reset(self, base_pose: Optional[Sequence[float]] = None, q: Optional[Sequence[float]] = None) -> None:
        """Back at rest at time 0: joint angles ``q`` (default home), base at (x, y, z[, qx, qy, qz, qw]) or standing at the origin."""
    def step(self, tau: Sequence[float], q: Optional[Sequence[float]] = None, qd: Optional[Sequence[float]] = None, kp: Optional[Sequence[float]] = None, kd: Optional[Sequence[float]] = None) -> npt.NDArray[np.bool_]:
        """One time step with 12 joint torques (N·m) and optional driver targets and gains (tau + kp (q − q_j) + kd (qd − qd_j)); returns where the torques were limited."""
    def state(self) -> Dict[str, Union[float, npt.NDArray[np.float64], npt.NDArray[np.bool_]]]:
        """time, base_position, base_orientation (qx, qy, qz, qw), base_linear_velocity, base_angular_velocity,
        q, qd, tau, foot_position (4, 3), foot_contact (4,), foot_force (4,), foot_normal (4, 3)."""
    def ground_height(self, x: float, y: float) -> float:
        """The ground height at (x, y) (m)."""
    @property
    def time(self) -> float: ...
    @property
    def dt(self) -> float: ...
    @property
    def joint_names(self) -> List[str]: ...
    @property
    def foot_names(self) -> List[str]: ...
    @property
    def home_pose(self) -> npt.NDArray[np.float64]: ...
    @property
    def effort_limits(self) -> npt.NDArray[np.float64]: ...
    @property
    def mass(self) -> float: ...

class Estimator:
    """The Go2's state estimator: base position, velocity and feet from IMU and leg kinematics, the ground plane under the feet."""

    def __init__(self, urdf: Optional[str] = None) -> None: ...
    def start(self, readings: Dict[str, Any], base_position: Sequence[float]) -> None:
        """Starts the estimate at base_position from the first readings (as Sim.read_sensors() gives)."""
    def update(self, readings: Dict[str, Any], dt: float, contact_trust: Optional[Sequence[float]] = None) -> Dict[str, Any]:
        """One update over dt seconds; contact_trust: 4 values in [0, 1] (default all 1); returns the estimate."""
    def estimate(self) -> Dict[str, Any]:
        """position, velocity, orientation, angular_velocity, feet (4, 3), contact_trust, ground_height, incline, cross_incline, slope, slope_direction."""
    @property
    def stats(self) -> Dict[str, int]: ...

def run_trial(
    gait: str = "trot",
    speed: float = 1.0,
    terrain: str = "flat",
    duration: float = 10.0,
    seed: int = 0,
    record: Optional[str] = None,
    noise: bool = False,
    sample_hz: Optional[float] = None,
    actuators: str = "go2",
    state: str = "estimated",
    config: Optional[str] = None,
    sections_json: Optional[str] = None,
) -> Tuple[str, Dict[str, npt.NDArray[np.generic]]]:
    """(summary JSON, time series arrays)."""

def sweep_trials(config_json: str) -> List[str]:
    """The sweep's trial keys as JSON, in order."""

def run_sweep_trial(config_json: str, key_json: str) -> str:
    """One trial's row as JSON."""

def run_sweep(config_json: str, jobs: Optional[int] = None, out: Optional[str] = None, resume: bool = False) -> List[str]:
    """Every row as JSON, in the order of sweep_trials."""

def build_map(records_json: str, coefficients: Optional[List[float]] = None) -> GaitMap:
    """The map of sweep rows."""

def run_strategy(
    map: GaitMap,
    course: str = "flat-slope",
    runs: int = 30,
    seed: int = 0,
    sweep_json: Optional[str] = None,
    estimate_terrain: bool = False,
    jobs: Optional[int] = None,
    actuators: str = "go2",
    state: str = "estimated",
    incline_map_json: Optional[str] = None,
    methods: Optional[List[str]] = None,
    config: Optional[str] = None,
    sections_json: Optional[str] = None,
) -> Tuple[str, str]:
    """(table JSON, full result JSON)."""

def resolve_settings(config: Optional[str] = None, sections_json: Optional[str] = None) -> str:
    """The settings document of a TOML file with keyword sections laid over it, checked, as JSON."""

def build_incline_map(records_json: str, coefficients: Optional[List[float]] = None) -> str:
    """quadgait's incline map of sweep rows (with mean_speed), as the map file's JSON."""
