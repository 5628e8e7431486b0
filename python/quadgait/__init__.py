"""quadgait: gait selection for a simulated Unitree Go2, from Python.

Five gaits (walk, trot, bound, run, trot-run), trials of the locomotion controller (convex MPC on a
Rapier simulation), the bare simulator for your own controller, sweeps (locally or on a Dask cluster),
velocity-gait maps and the multi-gait strategy. Everything runs in Rust with the GIL released; Ctrl-C
interrupts a long call with KeyboardInterrupt.

Errors are ``quadgait.Error`` and its subclasses: ``ConfigError`` (also a ValueError) for a bad
argument, ``FileError`` (an OSError; ``FileNotFound`` and ``FileExists`` below it, also
FileNotFoundError and FileExistsError) for files, ``SimulationError`` (a RuntimeError) for a run that
could not go on.

>>> import quadgait
>>> r = quadgait.run_trial(gait="trot", speed=1.0, duration=2.0)
>>> r.success, r.timeseries["q"].shape[1]
(True, 12)
"""

from __future__ import annotations

import json
import os
from typing import Any, Dict, Iterable, List, Optional, Sequence, Union

import numpy as np

from . import _native
from ._native import ConfigError, Error, Estimator, FileError, FileExists, FileNotFound, GaitMap, Sim, SimulationError, fsm_path, gaits

__version__: str = _native.__version__

__all__ = [
    "ConfigError",
    "Error",
    "Estimator",
    "FileError",
    "FileExists",
    "FileNotFound",
    "SimulationError",
    "GaitMap",
    "Sim",
    "TrialResult",
    "build_incline_map",
    "build_map",
    "fsm_path",
    "gaits",
    "run_trial",
    "strategy",
    "sweep",
    "sweep_trials",
]

PathLike = Union[str, "os.PathLike[str]"]


def _count(argument: str, value: Any, minimum: int = 0) -> int:
    """An integer argument of at least ``minimum``, or ValueError naming it."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise ConfigError(f"{argument}: {value!r} is not an integer")
    if value < minimum:
        raise ConfigError(f"{argument}: {value} is below {minimum}")
    return int(value)


class TrialResult:
    """The outcome of :func:`run_trial`.

    Every field of the summary is an attribute (``success``, ``fall_reason``, ``mean_speed``,
    ``distance``, ``cot``, ``stb``, ``energy``, ``sim_time``, ``wall_time``, ``rtf``, ``final_position``,
    ...); ``summary`` is the whole dict and ``timeseries`` a dict of numpy arrays, one row per sample:
    ``time`` (T,), ``base_position`` (T, 3), ``base_orientation`` (T, 4: qx, qy, qz, qw),
    ``base_linear_velocity`` and ``base_angular_velocity`` (T, 3, world frame), ``rpy`` (T, 3: roll,
    pitch, yaw), ``forward_speed`` (T,), ``q``, ``qd``, ``tau`` (T, 12), ``foot_height``, ``foot_force``
    (T, 4), ``contact`` and ``scheduled_stance`` (T, 4, bool), ``gait_id`` (T,: index into
    :func:`gaits`), ``transition`` (T, bool) and ``stb`` (T,: the instantaneous stability index).
    """

    def __init__(self, summary: Dict[str, Any], timeseries: Dict[str, np.ndarray]) -> None:
        self.summary = summary
        self.timeseries = timeseries

    def __getattr__(self, name: str) -> Any:
        summary = self.__dict__.get("summary", {})
        if name in summary:
            return summary[name]
        raise AttributeError(f"TrialResult has no field {name!r}; fields: {', '.join(summary)}")

    def __dir__(self) -> List[str]:
        return sorted(set(super().__dir__()) | set(self.summary))

    def __repr__(self) -> str:
        s = self.summary
        state = "ok" if s["success"] else f"fell: {s['fall_reason']}"
        return f"TrialResult({state}, mean_speed={s['mean_speed']:.3f} m/s, cot={s['cot']:.3f}, stb={s['stb']:.3f}, {len(self.timeseries['time'])} samples)"


Settings = Optional[Dict[str, Any]]


def _sections_json(**sections: Settings) -> Optional[str]:
    """The keyword arguments' settings sections as JSON for the native layer (None: none given)."""
    given = {name: table for name, table in sections.items() if table is not None}
    for name, table in given.items():
        if not isinstance(table, dict):
            raise ConfigError(f"{name}: a dict of settings (docs/settings.md), not {type(table).__name__}")
    return json.dumps(given, allow_nan=False) if given else None


def _world(engine: Optional[str], friction: Optional[float], plant: Settings) -> Dict[str, Settings]:
    """The ``engine`` and ``friction`` keywords as settings sections (``[engine] name``, ``[plant]
    friction``), ``plant`` kept."""
    if friction is not None:
        if not isinstance(friction, (int, float)) or isinstance(friction, bool):
            raise ConfigError(f"friction: a number (the world's μ), not {type(friction).__name__}")
        plant = {**(plant or {}), "friction": float(friction)}
    if engine is not None and not isinstance(engine, str):
        raise ConfigError(f"engine: 'rapier' or 'mujoco', not {type(engine).__name__}")
    return {"engine": None if engine is None else {"name": engine}, "plant": plant}


def _settings_text(config: Optional[PathLike], sections_json: Optional[str]) -> Optional[Dict[str, Any]]:
    """The settings document of ``config`` and the keyword sections, resolved by the native layer."""
    if config is None and sections_json is None:
        return None
    return json.loads(_native.resolve_settings(None if config is None else os.fspath(config), sections_json))


def run_trial(
    gait: str = "trot",
    speed: float = 1.0,
    terrain: str = "flat",
    duration: float = 10.0,
    seed: int = 0,
    record: Optional[PathLike] = None,
    noise: bool = False,
    sample_hz: Optional[float] = None,
    actuators: str = "go2",
    state: str = "estimated",
    config: Optional[PathLike] = None,
    controller: Settings = None,
    estimator: Settings = None,
    plant: Settings = None,
    sensors: Settings = None,
    engine: Optional[str] = None,
    friction: Optional[float] = None,
) -> TrialResult:
    """Runs one trial: stand, ramp up to ``speed`` (m/s) in ``gait`` on ``terrain``, then ``duration``
    seconds of evaluation window.

    ``terrain`` is a spec such as ``"flat"``, ``"slope:12"``, ``"flat-slope"``; ``seed`` sets the
    perturbations (and the sensor noise, with ``noise=True``); ``record`` writes every channel to a new
    MCAP file; ``sample_hz`` (Hz) samples the time series (default: every 1 ms control tick). The same
    arguments give the same result, bit for bit. ``actuators`` is ``"go2"`` (the Go2's motors, the
    default) or ``"ideal"``; the summary names it and carries the electrical CoT (``cot_electrical``)
    and what the motors did (``motors``: energy split, envelope share, peak and p99 joint speeds).
    ``state`` is ``"estimated"`` (default: the Go2's simulated IMU and encoders through the state
    estimator, and its ground plane under the feet) or ``"ground-truth"``; on estimated state the
    summary's ``estimation`` holds the estimate's errors (velocity RMSE, position drift, height,
    attitude and incline errors). ``noise`` adds noise to the true state and needs ``"ground-truth"``.

    Settings (docs/settings.md) as the command line's ``--config``: ``config`` is a TOML settings file;
    ``controller``, ``estimator``, ``plant`` and ``sensors`` are dicts laid over it and over Rust's
    defaults (e.g. ``controller={"mu": 0.5, "swing": {"laws": {"trot": "cartesian"}}}``); a field
    left out keeps its default. The summary's ``settings`` holds what the trial ran with.

    ``engine`` is ``"rapier"`` (quadgait's Go2, the default) or ``"mujoco"`` (Unitree's MJCF in MuJoCo
    3.17, stepping 2 ms; a package built with the ``mujoco`` feature); ``friction`` the world's μ
    (Rapier's ground, MuJoCo's feet and ground; default the engine's model: 0.8, 0.4). The summary's
    ``engine`` and ``friction`` name them (docs/engines.md).

    Raises ValueError for bad arguments, FileExistsError if ``record`` exists, KeyboardInterrupt on
    Ctrl-C (a recording is then complete up to the interruption).
    """
    sections = _sections_json(controller=controller, estimator=estimator, sensors=sensors, **_world(engine, friction, plant))
    summary, series = _native.run_trial(gait, float(speed), terrain, float(duration), _count("seed", seed), None if record is None else os.fspath(record), bool(noise), sample_hz, str(actuators), str(state), None if config is None else os.fspath(config), sections)
    return TrialResult(json.loads(summary), series)


def _sweep_config(
    speeds: Optional[Iterable[float]],
    gaits: Optional[Iterable[str]],
    terrains: Optional[Iterable[str]],
    reps: int,
    duration: float,
    seed: int,
    actuators: str = "go2",
    state: str = "estimated",
    settings: Optional[Dict[str, Any]] = None,
) -> str:
    if actuators not in ("go2", "ideal"):
        raise ConfigError(f"actuators: '{actuators}' is neither go2 nor ideal")
    if state not in ("estimated", "ground-truth"):
        raise ConfigError(f"state: '{state}' is neither estimated nor ground-truth")
    config: Dict[str, Any] = {"repetitions": _count("reps", reps, 1), "duration": float(duration), "seed": _count("seed", seed), "actuators": str(actuators), "state": str(state)}
    if speeds is not None:
        config["speeds"] = [float(v) for v in speeds]
    if gaits is not None:
        config["gaits"] = [str(g) for g in ([gaits] if isinstance(gaits, str) else gaits)]
    if terrains is not None:
        config["terrains"] = [str(t) for t in ([terrains] if isinstance(terrains, str) else terrains)]
    if settings:
        config["settings"] = settings
    return json.dumps(config)


def sweep_trials(
    speeds: Optional[Iterable[float]] = None,
    gaits: Optional[Iterable[str]] = None,
    terrains: Optional[Iterable[str]] = None,
    reps: int = 5,
    duration: float = 5.0,
    seed: int = 0,
    actuators: str = "go2",
    state: str = "estimated",
) -> "pandas.DataFrame":  # noqa: F821
    """The trials a :func:`sweep` with these arguments runs (gait, terrain, speed, speed_index, rep, seed)."""
    import pandas as pd

    config = _sweep_config(speeds, gaits, terrains, reps, duration, seed, actuators, state)
    return pd.DataFrame([json.loads(k) for k in _native.sweep_trials(config)])


def _dask_trial(config_json: str, key_json: str) -> str:
    """One sweep trial as a Dask task (runs in the worker's process)."""
    from quadgait import _native as native

    return native.run_sweep_trial(config_json, key_json)


def _frame(rows: Sequence[Dict[str, Any]]) -> "pandas.DataFrame":  # noqa: F821
    import pandas as pd

    return pd.DataFrame(list(rows))


def sweep(
    speeds: Optional[Iterable[float]] = None,
    gaits: Optional[Iterable[str]] = None,
    terrains: Optional[Iterable[str]] = None,
    reps: int = 5,
    duration: float = 5.0,
    seed: int = 0,
    jobs: Optional[int] = None,
    client: Any = None,
    out: Optional[PathLike] = None,
    resume: bool = False,
    actuators: str = "go2",
    state: str = "estimated",
    config: Optional[PathLike] = None,
    controller: Settings = None,
    estimator: Settings = None,
    plant: Settings = None,
    sensors: Settings = None,
    engine: Optional[str] = None,
    friction: Optional[float] = None,
) -> "pandas.DataFrame":  # noqa: F821
    """Runs every gait at every speed on every terrain, ``reps`` times, and returns a pandas DataFrame
    with one row per trial, in a fixed order (terrain, gait, speed, rep).

    Defaults are those of the paper (SPEC §6): speeds 0.3, 0.5, ..., 2.7 m/s, all five gaits, ``flat``
    and ``slope:12``, 5 repetitions, a 5 s window. Each trial's seed derives from ``seed`` and the trial,
    so the rows do not depend on where or how many at once the trials run.

    - ``jobs``: threads for a local sweep (default: all cores).
    - ``client``: a ``dask.distributed.Client``; each trial then runs as a Dask task on whatever cluster
      it reaches (the workers need ``quadgait`` installed). The rows equal a local run's.
    - ``out``: a folder; finished trials are appended to ``out/results.jsonl`` as they finish (as
      ``quadgait sweep --out`` does), so an interrupted sweep keeps them and ``resume=True`` runs the
      rest. Local only.

    Columns: gait, terrain, speed, speed_index, rep, seed, success, fall_reason, mean_speed, distance,
    cot, stb, energy, cot_electrical, electrical_energy, joint_speed_peak (hip, thigh, knee),
    velocity_rmse (the velocity estimate's error, on estimated state), stride_cot_median, strides,
    sim_time, wall_time, mpc_failures, saturated_ticks. ``actuators``: ``"go2"`` (default) or
    ``"ideal"``; ``state``: ``"estimated"`` (default) or ``"ground-truth"``. ``config`` (a TOML settings
    file) and the ``controller``, ``estimator``, ``plant`` and ``sensors`` dicts are laid over every
    trial's defaults, as in :func:`run_trial`; a results file's header records them. ``engine`` and
    ``friction`` as in :func:`run_trial`.
    """
    settings = _settings_text(config, _sections_json(controller=controller, estimator=estimator, sensors=sensors, **_world(engine, friction, plant)))
    config = _sweep_config(speeds, gaits, terrains, reps, duration, seed, actuators, state, settings)
    if client is not None:
        if out is not None:
            raise ConfigError("out: a results folder is for local sweeps; with a Dask client the rows come back to you")
        keys = _native.sweep_trials(config)
        futures = client.map(_dask_trial, [config] * len(keys), keys, pure=False)
        try:
            rows = client.gather(futures)
        except BaseException:
            client.cancel(futures)
            raise
        return _frame([json.loads(r) for r in rows])
    rows = _native.run_sweep(config, None if jobs is None else _count("jobs", jobs, 1), None if out is None else os.fspath(out), bool(resume))
    return _frame([json.loads(r) for r in rows])


_MAP_COLUMNS = ["terrain", "gait", "speed", "cot", "stb", "success"]


def _records_json(df: Any, argument: str, energy: str = "mechanical") -> str:
    if energy not in ("mechanical", "electrical"):
        raise ConfigError(f"energy: '{energy}' is neither mechanical nor electrical")
    columns = _MAP_COLUMNS if energy == "mechanical" else [c if c != "cot" else "cot_electrical" for c in _MAP_COLUMNS]
    missing = [c for c in columns if c not in getattr(df, "columns", [])]
    if missing:
        raise ConfigError(f"{argument}: a sweep DataFrame needs the columns {', '.join(columns)}; missing: {', '.join(missing)}")
    records = df[columns].rename(columns={"cot_electrical": "cot"}).to_dict(orient="records")
    for r in records:
        r["speed"], r["cot"], r["stb"], r["success"] = float(r["speed"]), float(r["cot"]), float(r["stb"]), bool(r["success"])
    return json.dumps(records)


def build_map(df: "pandas.DataFrame", coefficients: Optional[Sequence[float]] = None, energy: str = "mechanical") -> GaitMap:  # noqa: F821
    """The velocity-gait map of a sweep's DataFrame: for each terrain class and stability weight c
    (default 0.1, 0.3, 0.5, 0.7, 0.9), the gait of lowest mean J_e = c·STB + (1 − c)·CoT at each speed,
    with the CoT of ``energy``: ``"mechanical"`` (the paper's, default) or ``"electrical"``."""
    return _native.build_map(_records_json(df, "df", energy), None if coefficients is None else [float(c) for c in coefficients])


def build_incline_map(df: "pandas.DataFrame", coefficients: Optional[Sequence[float]] = None, energy: str = "mechanical") -> dict:  # noqa: F821
    """quadgait's incline map of a sweep's DataFrame (terrains ``flat`` and ``slope:DEG``; docs/strategy.md):
    per swept incline (degrees, + uphill) and c, the *eligible* gait of lowest mean J_e at each speed (a
    gait is eligible where every repetition stayed up and held the commanded speed, within 10 % or
    0.1 m/s), cells with none falling back to the most reliable gait and listed under
    ``["source"]["fallbacks"]``; under ``["ahead"]`` the maps of the views of the ground ahead
    (``same``, ``rise``, ``drop``) for the ``lookahead`` strategy. The map file's content as a dict
    (what :func:`strategy` takes)."""
    records = json.loads(_records_json(df, "df", energy))
    if "mean_speed" not in getattr(df, "columns", []):
        raise ConfigError("df: a sweep DataFrame needs the column mean_speed for an incline map")
    for r, v in zip(records, df["mean_speed"]):
        r["mean_speed"] = float(v)
    return json.loads(_native.build_incline_map(json.dumps(records), None if coefficients is None else [float(c) for c in coefficients]))


def strategy(
    map: GaitMap,
    course: str = "flat-slope",
    runs: int = 30,
    seed: int = 0,
    sweep: Optional["pandas.DataFrame"] = None,  # noqa: F821
    estimate_terrain: bool = False,
    jobs: Optional[int] = None,
    actuators: str = "go2",
    energy: str = "mechanical",
    state: str = "estimated",
    incline_map: Any = None,
    methods: Optional[Sequence[str]] = None,
    config: Optional[PathLike] = None,
    controller: Settings = None,
    estimator: Settings = None,
    plant: Settings = None,
    sensors: Settings = None,
    policy: Settings = None,
    engine: Optional[str] = None,
    friction: Optional[float] = None,
) -> "pandas.DataFrame":  # noqa: F821
    """A strategy comparison on ``course``, ``runs`` runs per method on the same seeded speeds and seeds.

    ``course``: ``flat-slope``, ``continuous-slope``, ``up-down`` (the paper's), ``speed-profile``,
    ``downhill-first``, ``friction-change``, ``random:SEED`` (a course drawn from the seed), a terrain
    with an end (``sections:4/0,6/-10``) or a course
    file (``.toml``; docs/strategy.md). ``methods``: names such as ``"trot"``, ``"wang"``,
    ``"multi-gait c=0.5"``, ``"adaptive c=0.5"``, ``"lookahead c=0.5"``; by default the paper's Table I,
    or with ``incline_map`` (a dict from :func:`build_incline_map`, or the path of a
    ``map-inclines.json``) quadgait's strategies ``adaptive c=0.5`` (blind) and ``lookahead c=0.5``
    (the ground ahead previewed; it needs the map's ``ahead`` layers, which :func:`build_incline_map`
    writes) against fixed trot, trot-run and bound, Wang's method and the paper's strategy.

    One row per method: ``successes``, ``runs`` and the Wilson interval of the success rate
    (``success_low``, ``success_high``); the means of ``cot``, ``stb`` and ``j_e`` with 95 % bootstrap
    intervals (``*_low``, ``*_high``); ``cot_electrical``, ``switches`` and ``transition_time`` (means per
    run); ``fallbacks``, ``outside``, ``kept`` and ``late`` (totals over the runs: entries into cells with no
    eligible gait, lookups beyond the map, gaits kept across a change of incline, changes dropped as
    too near a corner in view; quadgait's strategies only, 0 for the others). ``.attrs["comparisons"]``: the strategy against each other method, run by run on J_e (wins,
    mean difference and its interval, sign test, significance); ``.attrs["speeds"]``, ``.attrs["runs"]``.

    ``config`` (a TOML settings file) and the ``controller``, ``estimator``, ``plant`` and ``sensors``
    dicts are laid over every run's defaults as in :func:`run_trial`; ``policy`` (``selector``,
    ``preview``) over the map methods' selector and lookahead's reading of its scans.

    ``sweep`` (a :func:`sweep` DataFrame) gives Wang's terrain-agnostic map; without it, the map's
    c = 0.5 rows stand in. ``state``: ``"estimated"`` (default; the terrain then comes from the
    estimator's ground plane under the feet) or ``"ground-truth"``, where ``estimate_terrain`` takes it
    from the stance feet instead of the simulator. ``actuators``: ``"go2"`` (default) or ``"ideal"``;
    ``energy``: which CoT Wang's map is built from with ``sweep``.
    """
    import pandas as pd

    if not isinstance(map, GaitMap):
        raise TypeError(f"map: a quadgait.GaitMap is needed, not {type(map).__name__}")
    sweep_json = None if sweep is None else _records_json(sweep, "sweep", energy)
    if incline_map is None or isinstance(incline_map, dict):
        incline_json = None if incline_map is None else json.dumps(incline_map)
    else:
        try:
            with open(os.fspath(incline_map), encoding="utf-8") as f:
                incline_json = f.read()
        except (OSError, TypeError) as e:
            raise ConfigError(f"incline_map: {incline_map!r}: {e}") from None
    names = None if methods is None else [str(m) for m in methods]
    sections = _sections_json(controller=controller, estimator=estimator, sensors=sensors, policy=policy, **_world(engine, friction, plant))
    table, result = _native.run_strategy(map, course, _count("runs", runs, 1), _count("seed", seed), sweep_json, bool(estimate_terrain), None if jobs is None else _count("jobs", jobs, 1), str(actuators), str(state), incline_json, names, None if config is None else os.fspath(config), sections)
    rows = json.loads(table)
    full = json.loads(result)
    stats = {s["method"]: s for s in full["statistics"]["methods"]}
    records = []
    for r in rows:
        s = stats[r["method"]]
        records.append({
            "method": r["method"], "successes": r["successes"], "runs": r["runs"],
            "success_low": s["success"]["low"], "success_high": s["success"]["high"],
            "cot": s["cot"]["mean"], "cot_low": s["cot"]["low"], "cot_high": s["cot"]["high"],
            "stb": s["stb"]["mean"], "stb_low": s["stb"]["low"], "stb_high": s["stb"]["high"],
            "j_e": s["j_e"]["mean"], "j_e_low": s["j_e"]["low"], "j_e_high": s["j_e"]["high"],
            "cot_electrical": r["cot_electrical"], "switches": r["switches"], "transition_time": r["transition_time"],
            "fallbacks": r["fallbacks"], "outside": r["outside"], "kept": r["kept"], "late": r["late"],
        })
    df = pd.DataFrame(records)
    df.attrs["c"] = full["statistics"]["c"]
    df.attrs["strategy"] = full["statistics"]["strategy"]
    df.attrs["comparisons"] = full["statistics"]["baselines"]
    df.attrs["speeds"] = full["speeds"]
    df.attrs["runs"] = full["runs"]
    return df
